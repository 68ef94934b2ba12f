#pragma once
/// @file
/// The EHB's sensors as the DSP samples them (paper A §5, 1 kHz): a low-cost pedal
/// angle sensor read as pedal stroke (quantised, noisy), the motor rotor encoder
/// (integer counts), and master/wheel pressure transducers on a 12-bit ADC (noise,
/// quantisation, range clamp). All noise comes from a seeded `ehctl::Random`, so a
/// seed reproduces a run exactly.
///
/// Defaults and sources:
/// - pedal: 12 bit over 150 mm of pedal stroke (q = 36.6 µm), 1 LSB rms electrical
///   noise — the sensor estimation/pedal_stroke_filter.hpp's R is derived from;
/// - encoder: 4096 counts/rev (12-bit magnetic encoder typical of automotive BLDCs);
/// - pressure: 0–25 MPa transducer (passenger-car brake sensors span 0–25 MPa),
///   12-bit ADC (6.1 kPa/LSB), 10 kPa rms noise (0.04 % FS).

#include <cmath>
#include <cstdint>

#include "ehctl/core/math.hpp"
#include "ehctl/core/random.hpp"
#include "ehctl/core/status.hpp"
#include "ehctl/plant/adc.hpp"
#include "ehctl/plant/ehb_params.hpp"

namespace ehctl::plant {

template <typename T>
struct EhbSensorParams {
  T pedal_span = T(0.150);          ///< pedal-stroke range of the angle sensor [m]
  int pedal_bits = 12;              ///< resolution [bit]
  T pedal_noise_lsb = T(1.0);       ///< electrical noise [LSB rms]
  int encoder_counts_per_rev = 4096;  ///< [counts/rev]
  T pressure_range = T(25e6);       ///< full scale [Pa]
  int pressure_bits = 12;           ///< ADC resolution [bit]
  T pressure_noise = T(10e3);       ///< noise before quantisation [Pa rms]

  Status validate() const {
    EHCTL_RETURN_IF_ERROR(check::positive(pedal_span, "pedal_span"));
    if (pedal_bits < 1 || pedal_bits > 24)
      return Status::error(StatusCode::kOutOfRange, "pedal_bits", "must be in 1..24");
    EHCTL_RETURN_IF_ERROR(check::non_negative(pedal_noise_lsb, "pedal_noise_lsb"));
    if (encoder_counts_per_rev < 1)
      return Status::error(StatusCode::kOutOfRange, "encoder_counts_per_rev", "must be >= 1");
    EHCTL_RETURN_IF_ERROR(check::positive(pressure_range, "pressure_range"));
    if (pressure_bits < 1 || pressure_bits > 24)
      return Status::error(StatusCode::kOutOfRange, "pressure_bits", "must be in 1..24");
    return check::non_negative(pressure_noise, "pressure_noise");
  }

  T pedal_quantum() const { return pedal_span / std::ldexp(T(1), pedal_bits); }
  T pressure_quantum() const { return pressure_range / std::ldexp(T(1), pressure_bits); }
  T radians_per_count() const {
    return T(2) * EhbParams<T>::kPi / T(encoder_counts_per_rev);
  }
};

/// One DSP sample.
template <typename T>
struct EhbMeasurement {
  T pedal_stroke = T(0);              ///< [m], quantised
  std::int64_t encoder_counts = 0;    ///< motor angle [counts]
  T master_pressure = T(0);           ///< [Pa], quantised
  T wheel_pressure[EhbParams<T>::kMaxCircuits] = {};  ///< [Pa], quantised
};

template <typename T>
class EhbSensors {
 public:
  using Params = EhbSensorParams<T>;

  explicit EhbSensors(const Params& params = Params{}, std::uint64_t seed = 1)
      : params_(params), status_(params.validate()), random_(seed) {}

  const Params& params() const { return params_; }
  Status status() const { return status_; }
  void reseed(std::uint64_t seed) { random_.reseed(seed); }

  /// Sample the true pedal stroke [m], motor angle [rad] and pressures [Pa].
  template <typename PlantState>
  EhbMeasurement<T> sample(const PlantState& s, T true_pedal_stroke, int circuits) {
    EhbMeasurement<T> m;
    const T q_pedal = params_.pedal_quantum();
    m.pedal_stroke = sample_adc(true_pedal_stroke, q_pedal * params_.pedal_noise_lsb, q_pedal,
                                params_.pedal_span, random_);
    m.encoder_counts =
        static_cast<std::int64_t>(std::floor(T(s.theta) / params_.radians_per_count()));
    m.master_pressure = adc(T(s.master_pressure));
    for (int i = 0; i < circuits; ++i) m.wheel_pressure[i] = adc(T(s.wheel_pressure[i]));
    return m;
  }

  T adc(T pressure) {
    return sample_adc(pressure, params_.pressure_noise, params_.pressure_quantum(),
                      params_.pressure_range, random_);
  }

 private:
  Params params_;
  Status status_;
  Random random_;
};

}  // namespace ehctl::plant
