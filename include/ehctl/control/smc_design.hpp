#pragma once
/// @file
/// A stated design procedure for the sliding-mode pressure controller
/// (sliding_mode.hpp): from a specification to the gains λ, η, K, Φ. Nothing in it
/// looks at a closed-loop run.
///
/// On the control-oriented model (J, K_h) with `s = ė + λ·e` the control law makes,
/// inside the boundary layer, `ṡ = −r·s − (K_h/J)·ΔT` with the in-layer reaching rate
/// `r = η + K·K_h/(J·Φ)` and ΔT = T_f − T̂_f the friction the compensator misses. So:
///
/// 1. λ = spec.bandwidth: the error's pole on the surface [1/s].
/// 2. K = spec.switching_margin·Γ0 with Γ0 = spec.friction_bound ≥ |ΔT| (paper A's
///    K > Γ0): outside the layer s·ṡ < 0 whatever the friction error.
/// 3. r from the noise budget: the measured pressure's noise σ_p and the speed
///    estimate's σ_ω give s the noise σ_s = sqrt((λ·σ_p)² + (K_h·σ_ω)²), which the law
///    turns into torque noise (J/K_h)·r·σ_s, beside J·λ·σ_ω from its −(J/K_h)·λ·ė term.
///    The largest r with sqrt(((J/K_h)·r·σ_s)² + (J·λ·σ_ω)²) ≤ spec.torque_noise_limit,
///    capped at spec.max_rate_per_sample / Ts (a 1 kHz loop cannot place poles
///    beyond a fraction of its rate), is taken.
/// 4. r is split: the switching term gives spec.switching_share of it,
///    Φ = K·K_h/(J·share·r), and η = (1 − share)·r (η keeps the reaching fast far
///    outside the layer, where K alone would accelerate the rotor at only K/J).
///
/// What follows for the loop (reported with the gains): inside the layer
/// ṡ = −r·s − (K_h/J)·ΔT, i.e. e'' + (λ + r)·e' + λ·r·e = −(K_h/J)·ΔT, so a constant
/// friction error ΔT leaves |e| = ΔT·K_h/(J·λ·r) (`error_per_friction`), and the
/// torque noise above.
/// Units: Pa, rad/s, N·m, s.

#include <cmath>

#include "ehctl/core/fields.hpp"
#include "ehctl/core/status.hpp"

namespace ehctl::control {

/// The model the design needs (the control-oriented model's J and K_h).
template <typename T>
struct SmcDesignModel {
  T inertia = T(1.8e-4);          ///< J [kg·m²]
  T hydraulic_gain = T(3.3145e5);  ///< K_h [Pa/rad]
};

template <typename T>
struct SmcDesignSpec {
  T bandwidth = T(60);               ///< λ, the tracking error's pole [rad/s]
  T pressure_noise = T(1e4);         ///< σ_p of the measured pressure [Pa rms]
  T speed_noise = T(0.4);            ///< σ_ω of the speed estimate [rad/s rms]
  T friction_bound = T(0.3);         ///< Γ0 ≥ |T_f − T̂_f| over the operating range [N·m]
  T switching_margin = T(1.25);      ///< K/Γ0 [-], > 1
  T torque_noise_limit = T(0.05);    ///< torque noise the sensor noise may cause [N·m rms]
  T sample_time = T(1e-3);           ///< Ts [s]
  T max_rate_per_sample = T(0.2);    ///< cap on λ·Ts and r·Ts [-]
  T switching_share = T(0.5);        ///< fraction of r from K/Φ [-], in (0, 1]

  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    EHCTL_FIELD(v, self, bandwidth, "tracking error pole lambda", "rad/s", "spec");
    EHCTL_FIELD(v, self, pressure_noise, "measured pressure noise", "Pa rms",
                "sensor noise and 12-bit quantisation (ehb_sensors.hpp)");
    EHCTL_FIELD(v, self, speed_noise, "speed estimate noise", "rad/s rms",
                "encoder quantisation through the 2 ms filter (encoder_speed_noise)");
    EHCTL_FIELD(v, self, friction_bound, "Gamma0, bound on the compensator's error", "N*m",
                "spec (datasheet bound, docs/models.md)");
    EHCTL_FIELD(v, self, switching_margin, "K / Gamma0, > 1", "-", "spec");
    EHCTL_FIELD(v, self, torque_noise_limit, "torque noise the sensor noise may cause",
                "N*m rms", "spec");
    EHCTL_FIELD(v, self, max_rate_per_sample, "cap on lambda*Ts and r*Ts", "-",
                "a pole at most 1/5 of the sample rate");
    EHCTL_FIELD(v, self, switching_share, "share of the in-layer rate from K/Phi", "-", "spec");
  }

  Status validate() const {
    EHCTL_RETURN_IF_ERROR(check::positive(bandwidth, "bandwidth"));
    EHCTL_RETURN_IF_ERROR(check::non_negative(pressure_noise, "pressure_noise"));
    EHCTL_RETURN_IF_ERROR(check::non_negative(speed_noise, "speed_noise"));
    EHCTL_RETURN_IF_ERROR(check::positive(friction_bound, "friction_bound"));
    if (!(switching_margin > T(1)))
      return Status::error(StatusCode::kOutOfRange, "switching_margin", "must be > 1 (K > Gamma0)");
    EHCTL_RETURN_IF_ERROR(check::positive(torque_noise_limit, "torque_noise_limit"));
    EHCTL_RETURN_IF_ERROR(check::positive(sample_time, "sample_time"));
    EHCTL_RETURN_IF_ERROR(check::positive(max_rate_per_sample, "max_rate_per_sample"));
    if (!(switching_share > T(0) && switching_share <= T(1)))
      return Status::error(StatusCode::kOutOfRange, "switching_share", "must be in (0, 1]");
    if (bandwidth * sample_time > max_rate_per_sample)
      return Status::error(StatusCode::kOutOfRange, "bandwidth",
                           "above max_rate_per_sample / sample_time");
    return Status::ok();
  }
};

template <typename T>
struct SmcDesign {
  T lambda = T(0), reaching_rate = T(0), switching_gain = T(0), boundary_layer = T(0);
  T total_rate = T(0);          ///< r = η + K·K_h/(J·Φ) [1/s]
  bool rate_capped = false;     ///< r hit max_rate_per_sample / Ts (noise allowed more)
  T torque_noise = T(0);        ///< predicted [N·m rms]
  T error_per_friction = T(0);  ///< steady |e| per N·m of friction error, K_h/(J·λ·r) [Pa/(N·m)]
  Status status;
};

/// The noise of a backward-difference speed from an encoder of `radians_per_count`
/// [rad] at `sample_time` [s] through a first-order filter y += a·(x − y),
/// a = Ts/(τ + Ts): quantisation error uniform (q²/12 per reading, two readings per
/// difference), white, so the filter passes a/(2 − a) of its variance [rad/s rms].
template <typename T>
T encoder_speed_noise(T radians_per_count, T sample_time, T filter_time_constant) {
  const T a = sample_time / (filter_time_constant + sample_time);
  const T difference_variance =
      T(2) * radians_per_count * radians_per_count / T(12) / (sample_time * sample_time);
  return std::sqrt(difference_variance * a / (T(2) - a));
}

/// The procedure of the file comment; `status` names the spec field that makes it
/// impossible (then the gains are 0).
template <typename T>
SmcDesign<T> design_smc(const SmcDesignModel<T>& model, const SmcDesignSpec<T>& spec) {
  SmcDesign<T> d;
  d.status = spec.validate();
  if (!d.status) return d;
  if (!(model.inertia > T(0) && model.hydraulic_gain > T(0))) {
    d.status = Status::error(StatusCode::kOutOfRange, "model", "J and K_h must be > 0");
    return d;
  }
  const T j = model.inertia, kh = model.hydraulic_gain;
  const T lambda = spec.bandwidth;
  const T k = spec.switching_margin * spec.friction_bound;
  const T sigma_s = std::sqrt(lambda * spec.pressure_noise * lambda * spec.pressure_noise +
                              kh * spec.speed_noise * kh * spec.speed_noise);
  const T floor_noise = j * lambda * spec.speed_noise;  // the −(J/K_h)·λ·ė term's share
  if (!(spec.torque_noise_limit > floor_noise)) {
    d.status = Status::error(StatusCode::kOutOfRange, "torque_noise_limit",
                             "below J*lambda*speed_noise: no reaching rate fits the budget");
    return d;
  }
  const T r_cap = spec.max_rate_per_sample / spec.sample_time;
  T r = r_cap;
  if (sigma_s > T(0)) {
    const T r_noise = kh / (j * sigma_s) *
                      std::sqrt(spec.torque_noise_limit * spec.torque_noise_limit -
                                floor_noise * floor_noise);
    r = std::fmin(r_noise, r_cap);
  }
  d.rate_capped = r == r_cap;
  d.lambda = lambda;
  d.switching_gain = k;
  d.boundary_layer = k * kh / (j * spec.switching_share * r);
  d.reaching_rate = (T(1) - spec.switching_share) * r;
  d.total_rate = r;
  d.torque_noise = std::sqrt(j / kh * r * sigma_s * (j / kh * r * sigma_s) + floor_noise * floor_noise);
  d.error_per_friction = kh / (j * lambda * r);
  return d;
}

}  // namespace ehctl::control
