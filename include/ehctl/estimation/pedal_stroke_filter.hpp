#pragma once
/// @file
/// Pedal-stroke Kalman filter of paper A §4.1 (eq. 31): a constant-velocity model
/// with the pedal acceleration as input (or, when unknown, as process noise):
///
///   `x = [s, ṡ]ᵀ` (pedal stroke [m], stroke rate [m/s]),  `y = s + v`,
///   `F = [[1, Ts], [0, 1]]`,  `B = G = [Ts²/2, Ts]ᵀ`,  `H = [1, 0]`,
///   `Q = σ_a²·G·Gᵀ`,  `R = σ_y²`.
///
/// Q is the "piecewise-constant white acceleration" model: the unknown driver
/// acceleration is held over a sample with standard deviation σ_a, so the noise it
/// puts into `[s, ṡ]` is G·a. The steady state of this filter is the classic α–β
/// tracker, its gains fixed by the tracking index λ = σ_a·Ts²/σ_y (Kalata 1984).
///
/// Defaults (the reasoning and the resulting α, β in docs/tuning-notes.md "Pedal
/// sensor and pedal filter"):
/// - `Ts = 1 ms`: the DSP's 1 kHz sample rate (paper A §5).
/// - `σ_y = 38.1 µm`: the pedal sensor of plant/ehb_sensors.hpp, quantisation plus
///   1 LSB rms noise (pedal_sensor_noise_std()).
/// - `σ_a = 2 m/s²`: a normal brake apply (≈ 0.2 m/s of pedal speed within ≈ 0.1 s).
///
/// @code
///   const ehctl::estimation::PedalStrokeFilterf filter;      // defaults above
///   auto s = filter.initial_state();
///   filter.step(s, measured_pedal_stroke_m);                 // each 1 ms
///   const float stroke = filter.stroke(s), rate = filter.velocity(s);
/// @endcode

#include <cmath>
#include <utility>

#include "ehctl/core/fields.hpp"
#include "ehctl/core/status.hpp"
#include "ehctl/estimation/kalman_filter.hpp"
#include "ehctl/estimation/steady_state_kalman.hpp"

namespace ehctl::estimation {

/// Standard deviation [m] of the pedal stroke read through a quantised angle sensor
/// on the pedal arm: stroke per LSB `q = span_rad/2^bits·arm_radius_m`, uniform
/// quantisation error (q²/12) plus independent white noise `noise_lsb_rms` [LSB]:
/// `σ = q·sqrt(1/12 + noise_lsb_rms²)`.
template <typename T>
T pedal_sensor_noise_std(T span_rad, int bits, T noise_lsb_rms, T arm_radius_m) {
  const T q = span_rad / std::ldexp(T(1), bits) * arm_radius_m;
  return q * std::sqrt(T(1) / T(12) + noise_lsb_rms * noise_lsb_rms);
}

template <typename T>
struct PedalStrokeFilterParams {
  T sample_time = T(1e-3);          ///< Ts [s], > 0
  T acceleration_noise_std = T(2);  ///< σ_a [m/s²], > 0
  T measurement_noise_std =         ///< σ_y [m], > 0 (12 bit over 0.6 rad × 0.25 m, 1 LSB rms)
      pedal_sensor_noise_std(T(0.6), 12, T(1), T(0.25));
  T initial_stroke = T(0);          ///< s(0) [m]
  T initial_velocity = T(0);        ///< ṡ(0) [m/s]
  T initial_stroke_std = T(1e-3);   ///< σ of s(0) [m], >= 0 (pedal at rest ± 1 mm)
  T initial_velocity_std = T(0.1);  ///< σ of ṡ(0) [m/s], >= 0

  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    EHCTL_FIELD(v, self, sample_time, "Ts", "s", "");
    EHCTL_FIELD(v, self, acceleration_noise_std, "sigma_a, pedal acceleration noise", "m/s^2",
                "chosen (pedal_stroke_filter.hpp)");
    EHCTL_FIELD(v, self, measurement_noise_std, "sigma_y, stroke measurement noise", "m",
                "12 bit over 0.6 rad x 0.25 m, 1 LSB rms");
    EHCTL_FIELD(v, self, initial_stroke, "s(0)", "m", "");
    EHCTL_FIELD(v, self, initial_velocity, "ds/dt(0)", "m/s", "");
    EHCTL_FIELD(v, self, initial_stroke_std, "sigma of s(0)", "m", "pedal at rest +- 1 mm");
    EHCTL_FIELD(v, self, initial_velocity_std, "sigma of ds/dt(0)", "m/s", "");
  }

  Status validate() const {
    EHCTL_RETURN_IF_ERROR(check::positive(sample_time, "sample_time"));
    EHCTL_RETURN_IF_ERROR(check::positive(acceleration_noise_std, "acceleration_noise_std"));
    EHCTL_RETURN_IF_ERROR(check::positive(measurement_noise_std, "measurement_noise_std"));
    EHCTL_RETURN_IF_ERROR(check::finite(initial_stroke, "initial_stroke"));
    EHCTL_RETURN_IF_ERROR(check::finite(initial_velocity, "initial_velocity"));
    EHCTL_RETURN_IF_ERROR(check::non_negative(initial_stroke_std, "initial_stroke_std"));
    return check::non_negative(initial_velocity_std, "initial_velocity_std");
  }

  /// The generic filter's matrices (F, B, H, Q, R, x0, P0) as in the file comment.
  KalmanFilterParams<T, 2, 1, 1> kalman_params() const {
    KalmanFilterParams<T, 2, 1, 1> p;
    const T ts = sample_time;
    p.F << T(1), ts, T(0), T(1);
    p.B << ts * ts / T(2), ts;
    p.H << T(1), T(0);
    p.Q = acceleration_noise_std * acceleration_noise_std * (p.B * p.B.transpose());
    p.R(0, 0) = measurement_noise_std * measurement_noise_std;
    p.x0 << initial_stroke, initial_velocity;
    p.P0.setZero();
    p.P0(0, 0) = initial_stroke_std * initial_stroke_std;
    p.P0(1, 1) = initial_velocity_std * initial_velocity_std;
    return p;
  }
};

/// What the two pedal-stroke filters share; `KalmanT` is the filter that runs.
template <typename T, class KalmanT>
class PedalStrokeFilterOf {
 public:
  using Scalar = T;
  using Params = PedalStrokeFilterParams<T>;
  using Kalman = KalmanT;
  using State = typename Kalman::State;

  explicit PedalStrokeFilterOf(const Params& params = Params{})
      : PedalStrokeFilterOf(params, std::in_place, params.kalman_params()) {}

  const Params& params() const { return params_; }
  Status status() const { return status_; }
  const Kalman& kalman() const { return kalman_; }
  State initial_state() const { return kalman_.initial_state(); }

  /// One 1 ms sample: `measured_stroke` [m], known `pedal_acceleration` [m/s²]
  /// (0 when unknown). Returns false when the measurement was not finite and so
  /// not used (the state then holds the prediction).
  bool step(State& state, T measured_stroke, T pedal_acceleration = T(0)) const {
    return kalman_.step(state, typename Kalman::InputVector(pedal_acceleration),
                        typename Kalman::OutputVector(measured_stroke));
  }

  static T stroke(const State& state) { return state.x(0); }    ///< [m]
  static T velocity(const State& state) { return state.x(1); }  ///< [m/s]

 protected:
  /// The Kalman filter built in place from `args` (no copy: a small ECU stack).
  template <class... KalmanArgs>
  PedalStrokeFilterOf(const Params& params, std::in_place_t, KalmanArgs&&... args)
      : params_(params), kalman_(std::forward<KalmanArgs>(args)...) {
    status_ = params.validate();
    if (status_) status_ = kalman_.status();
  }

  Params params_;
  Kalman kalman_;
  Status status_;
};

/// Time-varying pedal-stroke filter (the gain follows P_k).
template <typename T>
class PedalStrokeFilter : public PedalStrokeFilterOf<T, KalmanFilter<T, 2, 1, 1>> {
 public:
  using PedalStrokeFilterOf<T, KalmanFilter<T, 2, 1, 1>>::PedalStrokeFilterOf;
};

/// Constant-gain pedal-stroke filter, as paper A runs it on the DSP.
template <typename T>
class SteadyStatePedalStrokeFilter
    : public PedalStrokeFilterOf<T, SteadyStateKalmanFilter<T, 2, 1, 1>> {
  using Base = PedalStrokeFilterOf<T, SteadyStateKalmanFilter<T, 2, 1, 1>>;

 public:
  using typename Base::Kalman;
  using typename Base::Params;
  using Base::Base;

  /// With the steady gain computed elsewhere (e.g. on the host, for an ECU image):
  /// no Riccati iteration, no double arithmetic here. The scalar checks of Params
  /// cover the matrices (Q = σ_a²·B·Bᵀ, R = σ_y² with σ_a, σ_y > 0).
  SteadyStatePedalStrokeFilter(const Params& params, const typename Kalman::GainMatrix& gain)
      : Base(params, std::in_place, params.kalman_params(), gain,
             typename Kalman::MatricesValid{}) {}

  /// Steady gain [K_s (–), K_v (1/s)]; α = K_s, β = K_v·Ts.
  const typename Kalman::GainMatrix& gain() const { return this->kalman_.gain(); }
};

using PedalStrokeFilterd = PedalStrokeFilter<double>;
using PedalStrokeFilterf = PedalStrokeFilter<float>;
using SteadyStatePedalStrokeFilterd = SteadyStatePedalStrokeFilter<double>;
using SteadyStatePedalStrokeFilterf = SteadyStatePedalStrokeFilter<float>;

}  // namespace ehctl::estimation
