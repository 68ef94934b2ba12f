#pragma once
/// @file
/// The EHS rig's transducers as the control computer samples them (paper B §2,
/// Table 1): chamber and pump pressures (Wika A-10, 0–400 bar), piston position from an
/// incremental encoder (Omron E6B2-CW6C, 1000 pulses/rev), and the load cell in series
/// with the spring (used for judging only, never fed back). Noise is seeded
/// (`ehctl::Random`), so a seed reproduces a run exactly.
///
/// Defaults and sources:
/// - pressure: 0–40 MPa (paper B Table 1), 16-bit DAQ (610 Pa/LSB), 10 kPa rms noise
///   (0.025 % FS; the A-10's 0.5 % accuracy is mostly static offset, not noise) —
///   9 N rms on the pressure-calculated force (p1 − p2)·A;
/// - encoder: 1000 pulses/rev (paper B Table 1) with ×4 quadrature decoding on a
///   measuring pulley of 0.04 m per revolution (chosen; the paper does not say how the
///   encoder sees the rod) = 10 µm per count;
/// - load cell: 0–10 kN class, 3 N rms noise (0.03 % FS, strain-gauge amplifier typical).
///
/// Units: Pa, m, N.

#include <cmath>
#include <cstdint>

#include "ehctl/core/math.hpp"
#include "ehctl/core/random.hpp"
#include "ehctl/core/fields.hpp"
#include "ehctl/core/status.hpp"
#include "ehctl/plant/adc.hpp"
#include "ehctl/plant/sensor_set.hpp"

namespace ehctl::plant {

template <typename T>
struct EhsSensorParams {
  T pressure_range = T(40e6);     ///< full scale [Pa]
  int pressure_bits = 16;         ///< DAQ resolution [bit]
  T pressure_noise = T(10e3);     ///< noise before quantisation [Pa rms]
  T encoder_resolution = T(1e-5); ///< position per count [m]
  T load_cell_noise = T(3.0);     ///< [N rms]

  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    EHCTL_FIELD(v, self, pressure_range, "pressure transducer full scale", "Pa",
                "0-400 bar, paper B Table 1");
    EHCTL_FIELD(v, self, pressure_bits, "DAQ resolution", "bit", "");
    EHCTL_FIELD(v, self, pressure_noise, "pressure noise before quantisation", "Pa rms",
                "0.025 % FS");
    EHCTL_FIELD(v, self, encoder_resolution, "piston position per encoder count", "m",
                "1000 P/R x4 on 0.04 m/rev, chosen (ehs_params.hpp)");
    EHCTL_FIELD(v, self, load_cell_noise, "load-cell noise", "N rms",
                "strain-gauge amplifier, chosen (ehs_params.hpp)");
  }

  Status validate() const {
    EHCTL_RETURN_IF_ERROR(check::positive(pressure_range, "pressure_range"));
    if (pressure_bits < 1 || pressure_bits > 24)
      return Status::error(StatusCode::kOutOfRange, "pressure_bits", "must be in 1..24");
    EHCTL_RETURN_IF_ERROR(check::non_negative(pressure_noise, "pressure_noise"));
    EHCTL_RETURN_IF_ERROR(check::positive(encoder_resolution, "encoder_resolution"));
    return check::non_negative(load_cell_noise, "load_cell_noise");
  }
  T pressure_quantum() const { return pressure_range / std::ldexp(T(1), pressure_bits); }
};

/// One DAQ sample.
template <typename T>
struct EhsMeasurement {
  T p1 = T(0), p2 = T(0), supply_pressure = T(0);  ///< [Pa], quantised
  std::int64_t encoder_counts = 0;                 ///< piston position [counts]
  T position = T(0);                               ///< counts × resolution [m]
  T load_cell = T(0);                              ///< spring force [N], noisy
};

template <typename T>
class EhsSensors : public SensorSet<EhsSensorParams<T>> {
  using Base = SensorSet<EhsSensorParams<T>>;
  using Base::params_;
  using Base::random_;

 public:
  using Base::Base;

  /// Sample a plant state; `spring_force` is the true spring force [N].
  template <typename PlantState>
  EhsMeasurement<T> sample(const PlantState& s, T spring_force) {
    EhsMeasurement<T> m;
    m.p1 = adc(T(s.p1));
    m.p2 = adc(T(s.p2));
    m.supply_pressure = adc(T(s.supply_pressure));
    m.encoder_counts =
        encoder_word(T(s.position) / params_.encoder_resolution);
    m.position = T(m.encoder_counts) * params_.encoder_resolution;
    m.load_cell = spring_force + params_.load_cell_noise * T(random_.gaussian());
    return m;
  }

  T adc(T pressure) {
    return sample_adc(pressure, params_.pressure_noise, params_.pressure_quantum(),
                      params_.pressure_range, random_);
  }
};

}  // namespace ehctl::plant
