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
  # the fast plant integrator (8 Rosenbrock sub-steps a tick, ~6x cheaper than the
  # 50-sub-step RK4 reference; docs/integration.md says how close it stays)
  plant.integration.method: rosenbrock
  plant.integration.rosenbrock_substeps: 8
  # true actuator friction +-50 % (the compensator keeps the nominal four lines)
  plant.friction.scale: {uniform: [0.5, 1.5]}
  # bulk modulus +-30 % of the nominal 1.2 GPa (temperature, entrained air)
  plant.bulk_modulus: {uniform: [0.7, 1.3], relative: true}
  # pressure-transducer zero offset +-0.05 MPa (nominal 0: an ideal zero)
  sensors.pressure_offset: {uniform: [-50000, 50000]}
