#pragma once
/// @file
/// The DC-motor servo's sensors as its controller samples them: an incremental
/// encoder on the motor shaft and the armature current through a shunt amplifier and
/// an ADC (`sample_adc`). Noise is seeded (`ehctl::Random`), so a seed reproduces a
/// run exactly.
///
/// Defaults and sources (chosen, of the class such a motor is sold with):
/// - encoder: 500 lines with ×4 quadrature decoding = 2000 counts/rev (3.14 mrad);
/// - current: bidirectional ±12 A (above the 10.4 A stall current at 24 V), offset to
///   mid-scale of a 12-bit converter (5.9 mA/LSB), 10 mA rms noise before
///   quantisation (shunt amplifier and PWM ripple left after its filter).
///
/// Units: rad, A.

#include <cmath>
#include <cstdint>

#include "ehctl/core/fields.hpp"
#include "ehctl/core/math.hpp"
#include "ehctl/core/random.hpp"
#include "ehctl/core/status.hpp"
#include "ehctl/plant/adc.hpp"
#include "ehctl/plant/sensor_set.hpp"

namespace ehctl::plant {

template <typename T>
struct DcmSensorParams {
  int encoder_counts_per_rev = 2000;  ///< counts per revolution after decoding [-]
  T current_range = T(12);            ///< ± full scale [A]
  int current_bits = 12;              ///< ADC resolution [bit]
  T current_noise = T(0.01);          ///< noise before quantisation [A rms]

  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    EHCTL_FIELD(v, self, encoder_counts_per_rev, "encoder counts per revolution (x4 decoded)",
                "-", "500-line encoder, chosen (dcm_sensors.hpp)");
    EHCTL_FIELD(v, self, current_range, "current sensor full scale, +-", "A",
                "above the 10.4 A stall current, chosen (dcm_sensors.hpp)");
    EHCTL_FIELD(v, self, current_bits, "current ADC resolution", "bit", "");
    EHCTL_FIELD(v, self, current_noise, "current noise before quantisation", "A rms",
                "shunt amplifier, chosen (dcm_sensors.hpp)");
  }

  Status validate() const {
    if (encoder_counts_per_rev < 1 || encoder_counts_per_rev > (1 << 24))
      return Status::error(StatusCode::kOutOfRange, "encoder_counts_per_rev",
                           "must be in 1..16777216");
    EHCTL_RETURN_IF_ERROR(check::positive(current_range, "current_range"));
    if (current_bits < 1 || current_bits > 24)
      return Status::error(StatusCode::kOutOfRange, "current_bits", "must be in 1..24");
    return check::non_negative(current_noise, "current_noise");
  }
  /// Angle per encoder count [rad].
  T encoder_resolution() const { return T(2) * kPi<T> / T(encoder_counts_per_rev); }
  /// One LSB of the current ADC [A].
  T current_quantum() const { return T(2) * current_range / std::ldexp(T(1), current_bits); }
};

/// One sample.
template <typename T>
struct DcmMeasurement {
  std::int64_t encoder_counts = 0;  ///< shaft angle [counts]
  T position = T(0);                ///< counts × resolution [rad]
  T current = T(0);                 ///< armature current [A], quantised
};

template <typename T>
class DcmSensors : public SensorSet<DcmSensorParams<T>> {
  using Base = SensorSet<DcmSensorParams<T>>;
  using Base::params_;
  using Base::random_;

 public:
  using Base::Base;

  /// Sample a plant state (position [rad], current [A]).
  template <typename PlantState>
  DcmMeasurement<T> sample(const PlantState& s) {
    DcmMeasurement<T> m;
    const T resolution = params_.encoder_resolution();
    m.encoder_counts = encoder_word(T(s.position) / resolution);
    m.position = T(m.encoder_counts) * resolution;
    // The bidirectional sensor sits at mid-scale of the converter's [0, 2·range].
    const T range = params_.current_range;
    m.current = sample_adc(T(s.current) + range, params_.current_noise, params_.current_quantum(),
                           T(2) * range, random_) -
                range;
    return m;
  }
};

}  // namespace ehctl::plant
