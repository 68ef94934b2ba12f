# EHB pedal test over the hardware spread, for the three controllers:
# 667 drawn plants x 3 controllers = 2001 runs.
#   ehctl campaign examples/campaigns/ehb_tolerances.yaml --out out/ehb_tolerances
# Keys are those of `ehctl params ehb`; values are SI, as there.
name: ehb-tolerances
seed: 2026
scenarios: [ehb-pedal]
controllers: [smc, pid, fuzzy]
friction_comp: [on]
samples: 667
parameters:
  # true actuator friction +-50 % (the compensator keeps the nominal four lines)
  plant.friction.scale: {uniform: [0.5, 1.5]}
  # bulk modulus +-30 % of the nominal 1.2 GPa (temperature, entrained air)
  plant.bulk_modulus: {uniform: [0.7, 1.3], relative: true}
  # The plant has no pressure-sensor offset parameter; the sensor's noise level
  # (nominal 10 kPa rms) is varied instead, 0-50 kPa rms.
  sensors.pressure_noise: {uniform: [0, 50000]}
