#pragma once
/// @file
/// Brake-booster mode (paper A §2, mode 1): the driver pushes the pedal cylinder, whose
/// pressure acts on the master piston through the low-pressure chamber, and the motor
/// multiplies that effort. The ECU asks the pressure loop for the master pressure that
/// the boosted force gives:
///
///   `p_des = i_b·F_rod / A_m`,
///
/// with F_rod the driver's push-rod force [N] (pedal force times the pedal ratio), A_m
/// the master piston area [m²] and i_b the booster ratio [-], the pedal feel: a larger
/// i_b brakes harder for the same foot force. The driver's own share F_rod reaches the
/// piston hydraulically; the loop's feedback makes the motor supply the rest.
///
/// @code
///   const ehctl::control::EhbBooster<double> booster({4.0, 3.8777e-4});
///   const double p_des = booster.pressure_request(340.0);  // 3.5 MPa for 100 N at the pedal
/// @endcode
#include <algorithm>
#include <cmath>

#include "ehctl/core/status.hpp"

namespace ehctl::control {

template <typename T>
struct EhbBoosterParams {
  T ratio = T(4);                ///< i_b [-], >= 1
  T piston_area = T(3.8777e-4);  ///< A_m [m²] (the plant's piston_area)

  Status validate() const {
    if (!(ratio >= T(1)))
      return Status::error(StatusCode::kOutOfRange, "ratio", "must be >= 1");
    return check::positive(piston_area, "piston_area");
  }
};

template <typename T>
class EhbBooster {
 public:
  using Params = EhbBoosterParams<T>;
  explicit EhbBooster(const Params& params = Params{}) : params_(params), status_(params.validate()) {}
  const Params& params() const { return params_; }
  Status status() const { return status_; }

  /// Desired master pressure [Pa] for the driver's push-rod force [N] (a pull is 0; NaN
  /// stays NaN for the controller's guard).
  T pressure_request(T push_rod_force) const {
    if (!status_) return T(0);
    return params_.ratio * std::max(push_rod_force, T(0)) / params_.piston_area;
  }

 private:
  Params params_;
  Status status_;
};

}  // namespace ehctl::control
