#pragma once
/// @file
/// The EHB's sensors as the DSP samples them (paper A §5, 1 kHz): the low-cost
/// angular sensor on the pedal link (paper A §4: "the pedal angle measured by a
/// low-cost angular sensor"; quantised, noisy), the motor rotor encoder (integer
/// counts), and master/wheel pressure transducers on a 12-bit ADC (noise,
/// quantisation, range clamp). All noise comes from a seeded `ehctl::Random`, so a
/// seed reproduces a run exactly.
///
/// Pedal angle: `θ_p = s_p / r_p` [rad], pedal stroke s_p [m] over the pad-to-pivot
/// arm radius r_p [m]. The stroke is the pad's travel along its arc, so the relation
/// is exact; a straight-line (chord) travel `2·r_p·sin(θ_p/2)` would be shorter by
/// θ_p²/24 relative, 1.3 % at full travel (0.55 rad). That small-angle error is
/// neglected, as paper A neglects it in its constant pedal ratio 3.4. The ECU turns
/// the angle back into stroke with its own copy of r_p
/// (control/ehb_pressure_controller.hpp, `pedal_arm_radius`).
///
/// Defaults (why each value, in docs/tuning-notes.md "Pedal sensor and pedal filter"):
/// - pedal arm r_p = 0.25 m (passenger cars: 0.25–0.30 m);
/// - pedal angle sensor: 12 bit over 0.6 rad (150 mm of pad travel at r_p),
///   1 LSB rms electrical noise (low-cost Hall sensor); the pedal filter's R is
///   derived from it (estimation/pedal_stroke_filter.hpp);
/// - encoder: 4096 counts/rev (12-bit magnetic encoder typical of automotive BLDCs);
/// - pressure: 0–25 MPa transducer (passenger-car brake sensors span 0–25 MPa),
///   12-bit ADC (6.1 kPa/LSB), 10 kPa rms noise (0.04 % FS).

#include <cmath>
#include <cstdint>

#include "ehctl/core/math.hpp"
#include "ehctl/core/random.hpp"
#include "ehctl/core/status.hpp"
#include "ehctl/plant/adc.hpp"
#include "ehctl/plant/sensor_set.hpp"
#include "ehctl/core/fields.hpp"
#include "ehctl/plant/ehb_params.hpp"

namespace ehctl::plant {

template <typename T>
struct EhbSensorParams {
  T pedal_arm_radius = T(0.25);     ///< pedal pad to pivot r_p [m]
  T pedal_angle_span = T(0.6);      ///< pedal-link angle range of the sensor [rad] (34.4°)
  int pedal_bits = 12;              ///< angle sensor resolution [bit]
  T pedal_noise_lsb = T(1.0);       ///< electrical noise [LSB rms]
  int encoder_counts_per_rev = 4096;  ///< [counts/rev]
  T pressure_range = T(25e6);       ///< full scale [Pa]
  int pressure_bits = 12;           ///< ADC resolution [bit]
  T pressure_noise = T(10e3);       ///< noise before quantisation [Pa rms]
  /// Zero-point offset of the pressure transducers [Pa]: they read p + offset. 0 =
  /// an ideal zero; brake transducers specify a total error band of about ±0.5 % of
  /// full scale (±0.125 MPa on 25 MPa), so tolerance studies vary it within that.
  T pressure_offset = T(0);

  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    EHCTL_FIELD(v, self, pedal_arm_radius, "pedal pad to pivot", "m",
                "cars 0.25-0.30 (push rod at /3.4 = 74 mm); angle = pad stroke (arc) / radius; "
                "the ECU takes stroke = angle * radius");
    EHCTL_FIELD(v, self, pedal_angle_span, "pedal-link angle sensor range", "rad",
                "34.4 deg = 150 mm of pad at 0.25 m, 12 bit -> 36.6 um of stroke per LSB");
    EHCTL_FIELD(v, self, pedal_bits, "pedal angle sensor resolution", "bit", "");
    EHCTL_FIELD(v, self, pedal_noise_lsb, "pedal angle sensor electrical noise", "LSB rms",
                "low-cost Hall sensor");
    EHCTL_FIELD(v, self, encoder_counts_per_rev, "motor encoder", "counts/rev",
                "12-bit magnetic encoder");
    EHCTL_FIELD(v, self, pressure_range, "pressure transducer full scale", "Pa",
                "0-25 MPa brake sensor");
    EHCTL_FIELD(v, self, pressure_bits, "pressure ADC resolution", "bit", "");
    EHCTL_FIELD(v, self, pressure_noise, "pressure noise before quantisation", "Pa rms",
                "0.04 % of full scale");
    EHCTL_FIELD(v, self, pressure_offset, "pressure transducer zero offset (reads p + offset)",
                "Pa", "0 = ideal; transducer error bands are about +-0.5 % of full scale");
  }

  Status validate() const {
    EHCTL_RETURN_IF_ERROR(check::positive(pedal_arm_radius, "pedal_arm_radius"));
    EHCTL_RETURN_IF_ERROR(check::positive(pedal_angle_span, "pedal_angle_span"));
    if (pedal_bits < 1 || pedal_bits > 24)
      return Status::error(StatusCode::kOutOfRange, "pedal_bits", "must be in 1..24");
    EHCTL_RETURN_IF_ERROR(check::non_negative(pedal_noise_lsb, "pedal_noise_lsb"));
    if (encoder_counts_per_rev < 1 || encoder_counts_per_rev > (1 << 24))
      return Status::error(StatusCode::kOutOfRange, "encoder_counts_per_rev",
                           "must be in [1, 2^24]");
    EHCTL_RETURN_IF_ERROR(check::positive(pressure_range, "pressure_range"));
    if (pressure_bits < 1 || pressure_bits > 24)
      return Status::error(StatusCode::kOutOfRange, "pressure_bits", "must be in 1..24");
    EHCTL_RETURN_IF_ERROR(check::non_negative(pressure_noise, "pressure_noise"));
    EHCTL_RETURN_IF_ERROR(check::finite(pressure_offset, "pressure_offset"));
    if (std::abs(pressure_offset) > pressure_range)
      return Status::error(StatusCode::kOutOfRange, "pressure_offset",
                           "must be within +-pressure_range");
    return Status::ok();
  }

  /// One LSB of the pedal angle sensor [rad].
  T pedal_angle_quantum() const { return pedal_angle_span / std::ldexp(T(1), pedal_bits); }
  /// The pedal-link angle [rad] at pedal stroke `stroke` [m] (arc, see the file comment).
  T pedal_angle(T stroke) const { return stroke / pedal_arm_radius; }
  T pressure_quantum() const { return pressure_range / std::ldexp(T(1), pressure_bits); }
  T radians_per_count() const {
    return T(2) * kPi<T> / T(encoder_counts_per_rev);
  }
};

/// One DSP sample.
template <typename T>
struct EhbMeasurement {
  T pedal_angle = T(0);               ///< pedal-link angle [rad], quantised
  std::int64_t encoder_counts = 0;    ///< motor angle [counts]
  T master_pressure = T(0);           ///< [Pa], quantised
  T wheel_pressure[EhbParams<T>::kMaxCircuits] = {};  ///< [Pa], quantised
};

template <typename T>
class EhbSensors : public SensorSet<EhbSensorParams<T>> {
  using Base = SensorSet<EhbSensorParams<T>>;
  using Base::params_;
  using Base::random_;

 public:
  using Base::Base;

  /// Sample the pedal angle at the true pedal stroke [m], the motor angle [rad] and
  /// the pressures [Pa].
  template <typename PlantState>
  EhbMeasurement<T> sample(const PlantState& s, T true_pedal_stroke, int circuits) {
    EhbMeasurement<T> m;
    const T q_pedal = params_.pedal_angle_quantum();
    m.pedal_angle =
        sample_adc(params_.pedal_angle(true_pedal_stroke), q_pedal * params_.pedal_noise_lsb,
                   q_pedal, params_.pedal_angle_span, random_);
    m.encoder_counts =
        encoder_word(T(s.theta) / params_.radians_per_count());
    m.master_pressure = adc(T(s.master_pressure));
    for (int i = 0; i < circuits; ++i) m.wheel_pressure[i] = adc(T(s.wheel_pressure[i]));
    return m;
  }

  T adc(T pressure) {
    return sample_adc(pressure + params_.pressure_offset, params_.pressure_noise,
                      params_.pressure_quantum(),
                      params_.pressure_range, random_);
  }
};

}  // namespace ehctl::plant
