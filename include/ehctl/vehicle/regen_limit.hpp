#pragma once
/// @file
/// The electric machine's regenerative braking limit at the wheels as a function of
/// vehicle speed v [m/s]: constant torque up to the corner speed, constant power above
/// it, faded out at low speed where the machine's back-EMF is too small to charge:
///
///   `T_max(v) = w(v)·min(T_peak, P_max·r_w / v)`,
///   `w(v) = clamp((v − v_off)/(v_full − v_off), 0, 1)`.
///
/// Units SI: N·m (at the wheels, through the reduction gear), W, m/s, m.
///
/// @code
///   const ehctl::vehicle::RegenLimit<double> regen;          // defaults below
///   const double t = regen.max_wheel_torque(15.0, 0.31);     // [N·m] at 54 km/h
/// @endcode
#include <algorithm>

#include "ehctl/core/fields.hpp"
#include "ehctl/core/status.hpp"

namespace ehctl::vehicle {

template <typename T>
struct RegenLimitParams {
  /// T_peak [N·m] at the wheels: chosen, 1000 N·m ≈ 3.2 kN at 0.31 m, 0.22 g for
  /// 1500 kg — around the 0.2 g many EVs allow for regeneration alone.
  T peak_wheel_torque = T(1000);
  /// P_max [W]: chosen, 50 kW — compact-EV machines of 80–110 kW regenerate about half
  /// their traction power, held back by the battery's charge acceptance.
  T max_power = T(50e3);
  /// v_full [m/s]: full regeneration from 4 m/s (14 km/h) up.
  T full_speed = T(4.0);
  /// v_off [m/s]: none below 1.5 m/s (5 km/h): the friction brakes stop the car.
  T off_speed = T(1.5);

  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    EHCTL_FIELD(v, self, peak_wheel_torque, "regenerative torque limit at the wheels", "N*m",
                "chosen: 0.22 g for 1500 kg (regen_limit.hpp)");
    EHCTL_FIELD(v, self, max_power, "regenerative power limit", "W",
                "chosen: half a compact EV's traction power (regen_limit.hpp)");
    EHCTL_FIELD(v, self, full_speed, "full regeneration from this speed up", "m/s", "chosen");
    EHCTL_FIELD(v, self, off_speed, "no regeneration below this speed", "m/s", "chosen");
  }

  Status validate() const {
    EHCTL_RETURN_IF_ERROR(check::non_negative(peak_wheel_torque, "peak_wheel_torque"));
    EHCTL_RETURN_IF_ERROR(check::non_negative(max_power, "max_power"));
    EHCTL_RETURN_IF_ERROR(check::non_negative(off_speed, "off_speed"));
    if (!(full_speed > off_speed))
      return Status::error(StatusCode::kOrdering, "full_speed", "must be > off_speed");
    return Status::ok();
  }
};

template <typename T>
class RegenLimit {
 public:
  using Params = RegenLimitParams<T>;

  explicit RegenLimit(const Params& params = Params{}) : params_(params), status_(params.validate()) {}
  const Params& params() const { return params_; }
  Status status() const { return status_; }

  /// T_max(v) [N·m] at speed v [m/s] with wheel radius r_w [m]; 0 for invalid params.
  T max_wheel_torque(T speed, T wheel_radius) const {
    if (!status_ || !(speed > params_.off_speed)) return T(0);
    const T fade =
        std::min(T(1), (speed - params_.off_speed) / (params_.full_speed - params_.off_speed));
    return fade * std::min(params_.peak_wheel_torque, params_.max_power * wheel_radius / speed);
  }

 private:
  Params params_;
  Status status_;
};

}  // namespace ehctl::vehicle
