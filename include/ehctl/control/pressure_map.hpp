#pragma once
/// @file
/// Desired master-cylinder pressure from the driver's pedal (paper A §4.2, eq. 28):
///
///   `x_pr = s_pedal / i_pedal`,  `d = x_pr − x_idle`,
///   `p_des = 0` for d <= 0,  `p_des = min(a·d + b·d², p_max)` for d > 0,
///
/// with x_pr the push-rod stroke [m], i_pedal = 3.4 the pedal ratio, x_idle = 2.8 mm
/// the idle stroke (master-cylinder idle stroke plus pad air gap: no pressure while
/// the compensation port is open), p in Pa. Once the curve reaches p_max it stays
/// there, so the map is monotone non-decreasing even when b < 0 (validate() demands
/// that a b < 0 curve reach p_max before its vertex).
///
/// The map is a brake's measured P–S characteristic. Paper A measured its own on the
/// vehicle (§4.2, Fig. 7; the fitted numbers are lost); `ehctl` measures the plant's
/// with `ehctl identify ps-curve` (slow push-rod ramp in backup braking) and
/// fit_pressure_map_with_idle(), which finds the idle stroke from the data too, and
/// the controller uses that fit. The defaults below are only a placeholder of the
/// same shape (a gentle bite a = 1e8 Pa/m, progressive b = 8e9 Pa/m², clamp p_max =
/// 15 MPa, a usual upper limit of passenger-car brake circuits).
///
/// Non-finite strokes give NaN, on purpose: the controller's non-finite guard then
/// holds a safe output and flags the fault, instead of a silent 0 releasing the brake.
///
/// @code
///   const ehctl::control::PressureMapd map;          // defaults above
///   const double p_des = map.pressure(pedal_stroke);  // [Pa] from pedal stroke [m]
/// @endcode

#include <cmath>
#include <cstddef>

#include "ehctl/core/fields.hpp"
#include "ehctl/core/status.hpp"

namespace ehctl::control {

template <typename T>
struct PressureMapParams {
  T pedal_ratio = T(3.4);     ///< pedal stroke / push-rod stroke [-], > 0 (paper A §4)
  T idle_stroke = T(2.8e-3);  ///< push-rod idle stroke x_idle [m], >= 0 (paper A §4.2)
  T a = T(1e8);               ///< linear coefficient [Pa/m], >= 0
  T b = T(8e9);               ///< quadratic coefficient [Pa/m²]; < 0 only if p_max comes first
  T p_max = T(15e6);          ///< clamp [Pa], > 0

  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    EHCTL_FIELD(v, self, pedal_ratio, "pedal stroke / push-rod stroke", "-", "paper A 4");
    EHCTL_FIELD(v, self, idle_stroke, "push-rod idle stroke x_idle", "m", "paper A 4.2");
    EHCTL_FIELD(v, self, a, "linear coefficient of p(d) = a*d + b*d^2", "Pa/m", "pressure_map.hpp");
    EHCTL_FIELD(v, self, b, "quadratic coefficient", "Pa/m^2", "pressure_map.hpp");
    EHCTL_FIELD(v, self, p_max, "pressure clamp", "Pa", "pressure_map.hpp");
  }

  Status validate() const {
    EHCTL_RETURN_IF_ERROR(check::positive(pedal_ratio, "pedal_ratio"));
    EHCTL_RETURN_IF_ERROR(check::non_negative(idle_stroke, "idle_stroke"));
    EHCTL_RETURN_IF_ERROR(check::non_negative(a, "a"));
    EHCTL_RETURN_IF_ERROR(check::finite(b, "b"));
    EHCTL_RETURN_IF_ERROR(check::positive(p_max, "p_max"));
    if (a == T(0) && b <= T(0)) {
      return Status::error(StatusCode::kNotPositive, "b",
                           "must be > 0 when a = 0 (the map would never rise)");
    }
    // Vertex of a·d + b·d² (b < 0) at d* = −a/(2b) with value −a²/(4b): it must not
    // lie below p_max, or the curve would turn down before the clamp.
    if (b < T(0) && a * a < -T(4) * b * p_max) {
      return Status::error(StatusCode::kOutOfRange, "b",
                           "a·d + b·d² must reach p_max before it turns down (a² >= −4·b·p_max)");
    }
    return Status::ok();
  }
};

template <typename T>
class PressureMap {
 public:
  using Scalar = T;
  using Params = PressureMapParams<T>;

  explicit PressureMap(const Params& params = Params{})
      : params_(params), status_(params.validate()) {
    // Smaller root of b·d² + a·d − p_max = 0 in the cancellation-free form
    // 2·p_max / (a + sqrt(a² + 4·b·p_max)); valid for b of either sign.
    const T disc = params_.a * params_.a + T(4) * params_.b * params_.p_max;
    saturation_offset_ = disc >= T(0) ? T(2) * params_.p_max / (params_.a + std::sqrt(disc)) : T(0);
  }

  const Params& params() const { return params_; }
  Status status() const { return status_; }

  /// Push-rod stroke [m] from pedal stroke [m].
  T push_rod_stroke(T pedal_stroke) const { return pedal_stroke / params_.pedal_ratio; }

  /// Desired pressure [Pa] from push-rod stroke [m].
  T pressure_from_push_rod(T push_rod_stroke_m) const {
    const T d = push_rod_stroke_m - params_.idle_stroke;
    if (d <= T(0)) return T(0);
    if (d >= saturation_offset_) return params_.p_max;
    return d * (params_.a + params_.b * d);  // NaN stays NaN (see file comment)
  }

  /// Desired pressure [Pa] from pedal stroke [m].
  T pressure(T pedal_stroke) const { return pressure_from_push_rod(push_rod_stroke(pedal_stroke)); }

  /// Push-rod stroke [m] at which p_max is reached.
  T saturation_push_rod_stroke() const { return params_.idle_stroke + saturation_offset_; }

 private:
  Params params_;
  Status status_;
  T saturation_offset_ = T(0);
};

/// Result of fit_pressure_map().
template <typename T>
struct PressureMapFit {
  Status status;                ///< ok, bad input, or the fitted params' validation error
  PressureMapParams<T> params;  ///< `base` with a, b replaced by the fit
  T rms_residual = T(0);        ///< RMS of p − (a·d + b·d²) over the points used [Pa]
  std::size_t points_used = 0;  ///< samples beyond the idle stroke
};

/// Least-squares fit of a, b to a measured P–S characteristic (setup time, no
/// allocation). `push_rod_stroke` [m] and `pressure` [Pa] have `n` samples; only
/// those beyond `base.idle_stroke` enter (inside it the model is 0 by definition),
/// and at least two distinct ones are needed. Minimises Σ(p − a·d − b·d²)² through
/// the 2×2 normal equations in double, with d scaled by its maximum so that the
/// system stays well conditioned (d ~ 1e-2 m would otherwise put d⁴ ~ 1e-8 beside
/// d² ~ 1e-4). The fitted curve is not clamped: samples above p_max still count.
template <typename T>
PressureMapFit<T> fit_pressure_map(const T* push_rod_stroke, const T* pressure, std::size_t n,
                                   const PressureMapParams<T>& base = PressureMapParams<T>{}) {
  PressureMapFit<T> fit;
  fit.params = base;
  if (push_rod_stroke == nullptr || pressure == nullptr) {
    fit.status = Status::error(StatusCode::kInvalidInput, "push_rod_stroke", "null data pointer");
    return fit;
  }
  const double idle = double(base.idle_stroke);
  double d_max = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(push_rod_stroke[i])) {
      fit.status =
          Status::error(StatusCode::kNotFinite, "push_rod_stroke", "every sample must be finite");
      return fit;
    }
    if (!std::isfinite(pressure[i])) {
      fit.status = Status::error(StatusCode::kNotFinite, "pressure", "every sample must be finite");
      return fit;
    }
    const double d = double(push_rod_stroke[i]) - idle;
    if (d > d_max) d_max = d;
  }
  // Normal equations in the scaled variable s = d/d_max: [S2 S3; S3 S4]·c = [Sp1; Sp2].
  double s2 = 0, s3 = 0, s4 = 0, sp1 = 0, sp2 = 0;
  std::size_t used = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double d = double(push_rod_stroke[i]) - idle;
    if (d <= 0.0) continue;
    const double s = d / d_max, p = double(pressure[i]);
    s2 += s * s;
    s3 += s * s * s;
    s4 += s * s * s * s;
    sp1 += p * s;
    sp2 += p * s * s;
    ++used;
  }
  fit.points_used = used;
  const double det = s2 * s4 - s3 * s3;
  // Cauchy–Schwarz: det >= 0, = 0 iff all s are equal; relative test for round-off.
  if (used < 2 || !(det > 1e-12 * s2 * s4)) {
    fit.status = Status::error(StatusCode::kInvalidInput, "push_rod_stroke",
                               "need at least two distinct strokes beyond the idle stroke");
    return fit;
  }
  const double c1 = (sp1 * s4 - sp2 * s3) / det;
  const double c2 = (s2 * sp2 - s3 * sp1) / det;
  const double a = c1 / d_max, b = c2 / (d_max * d_max);
  double sse = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double d = double(push_rod_stroke[i]) - idle;
    if (d <= 0.0) continue;
    const double r = double(pressure[i]) - d * (a + b * d);
    sse += r * r;
  }
  fit.params.a = T(a);
  fit.params.b = T(b);
  fit.rms_residual = T(std::sqrt(sse / double(used)));
  fit.status = fit.params.validate();
  return fit;
}

/// Result of fit_pressure_map_with_idle().
template <typename T>
struct PressureMapIdleFit {
  Status status;                ///< ok, bad input, or the fitted params' validation error
  PressureMapParams<T> params;  ///< `base` with idle_stroke, a, b replaced by the fit
  T rms_residual = T(0);        ///< RMS of the quadratic's residual over the points used [Pa]
  std::size_t points_used = 0;  ///< samples with pressure in [p_min, p_fit_max]
};

/// Fit of a measured P–S characteristic whose idle stroke is unknown (paper A
/// §4.2: "after the idle stroke is compensated, the data fit a quadratic"): a
/// quadratic `p = c0 + c1·x + c2·x²` by least squares over the samples whose
/// pressure lies in [p_min, p_fit_max] (above the pad-contact knee, below where the
/// driver's push ran out), the idle stroke its root x_0 on the low side of the data,
/// and a = c1 + 2·c2·x_0, b = c2 (the same curve written as a·d + b·d², d = x − x_0).
/// Setup-time code: no allocation, 3×3 normal equations in double with x centred
/// and scaled.
template <typename T>
PressureMapIdleFit<T> fit_pressure_map_with_idle(
    const T* push_rod_stroke, const T* pressure, std::size_t n, T p_min, T p_fit_max,
    const PressureMapParams<T>& base = PressureMapParams<T>{}) {
  PressureMapIdleFit<T> fit;
  fit.params = base;
  if (push_rod_stroke == nullptr || pressure == nullptr) {
    fit.status = Status::error(StatusCode::kInvalidInput, "push_rod_stroke", "null data pointer");
    return fit;
  }
  double x_lo = 0, x_hi = 0, mean = 0;
  std::size_t used = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(push_rod_stroke[i]) || !std::isfinite(pressure[i])) {
      fit.status = Status::error(StatusCode::kNotFinite, "push_rod_stroke",
                                 "every sample must be finite");
      return fit;
    }
    if (!(pressure[i] >= p_min && pressure[i] <= p_fit_max)) continue;
    const double x = double(push_rod_stroke[i]);
    x_lo = used == 0 ? x : std::fmin(x_lo, x);
    x_hi = used == 0 ? x : std::fmax(x_hi, x);
    mean += x;
    ++used;
  }
  fit.points_used = used;
  if (used < 3 || !(x_hi > x_lo)) {
    fit.status = Status::error(StatusCode::kInvalidInput, "pressure",
                               "need three distinct strokes with pressure in [p_min, p_fit_max]");
    return fit;
  }
  mean /= double(used);
  const double scale = x_hi - x_lo;
  // Normal equations in s = (x − mean)/scale: M·c = r, M_jk = Σ s^(j+k).
  double m[5] = {0, 0, 0, 0, 0}, r[3] = {0, 0, 0};
  for (std::size_t i = 0; i < n; ++i) {
    if (!(pressure[i] >= p_min && pressure[i] <= p_fit_max)) continue;
    const double sv = (double(push_rod_stroke[i]) - mean) / scale, p = double(pressure[i]);
    double pw = 1;
    for (int k = 0; k < 5; ++k) {
      m[k] += pw;
      if (k < 3) r[k] += p * pw;
      pw *= sv;
    }
  }
  // Cramer's rule on the symmetric 3×3 [[m0 m1 m2][m1 m2 m3][m2 m3 m4]].
  auto det3 = [](double a, double b, double c, double d, double e, double f, double g, double h,
                 double k) { return a * (e * k - f * h) - b * (d * k - f * g) + c * (d * h - e * g); };
  const double det = det3(m[0], m[1], m[2], m[1], m[2], m[3], m[2], m[3], m[4]);
  if (!(std::fabs(det) > 1e-14 * m[0] * m[2] * m[4])) {
    fit.status = Status::error(StatusCode::kInvalidInput, "push_rod_stroke",
                               "strokes too close together for a quadratic");
    return fit;
  }
  const double e0 = det3(r[0], m[1], m[2], r[1], m[2], m[3], r[2], m[3], m[4]) / det;
  const double e1 = det3(m[0], r[0], m[2], m[1], r[1], m[3], m[2], r[2], m[4]) / det;
  const double e2 = det3(m[0], m[1], r[0], m[1], m[2], r[1], m[2], m[3], r[2]) / det;
  // Back to x: p = c0 + c1·x + c2·x².
  const double c2 = e2 / (scale * scale);
  const double c1 = e1 / scale - 2.0 * c2 * mean;
  const double c0 = e0 - e1 * mean / scale + e2 * mean * mean / (scale * scale);
  // Root on the low side: where the curve, followed down from the data, reaches 0.
  double x0;
  if (std::fabs(c2) * scale * scale < 1e-12 * std::fabs(c1 * scale)) {
    x0 = -c0 / c1;
  } else {
    const double disc = c1 * c1 - 4.0 * c2 * c0;
    if (!(disc >= 0.0)) {
      fit.status = Status::error(StatusCode::kInvalidInput, "pressure",
                                 "the fitted quadratic never reaches 0: no idle stroke");
      return fit;
    }
    const double q = -0.5 * (c1 + (c1 >= 0 ? 1.0 : -1.0) * std::sqrt(disc));
    const double r1 = q / c2, r2 = c0 / q;
    // The root where the slope is positive (the curve rises out of it).
    x0 = (c1 + 2.0 * c2 * r1) > 0.0 ? r1 : r2;
  }
  double sse = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!(pressure[i] >= p_min && pressure[i] <= p_fit_max)) continue;
    const double x = double(push_rod_stroke[i]);
    const double res = double(pressure[i]) - (c0 + x * (c1 + c2 * x));
    sse += res * res;
  }
  fit.params.idle_stroke = T(x0);
  fit.params.a = T(c1 + 2.0 * c2 * x0);
  fit.params.b = T(c2);
  fit.rms_residual = T(std::sqrt(sse / double(used)));
  fit.status = fit.params.validate();
  return fit;
}

using PressureMapd = PressureMap<double>;
using PressureMapf = PressureMap<float>;

}  // namespace ehctl::control
