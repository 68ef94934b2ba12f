#pragma once
/// @file
/// Tracking metrics over sampled `(t, reference, actual)`, as docs/interfaces.md defines
/// them for `ehctl sim`. Everything is an accumulator: `add()` is O(1), allocates
/// nothing, and the figures are read at any time. Sums are kept in double whatever
/// T is, so that a float run and a double run are judged by the same ruler (their
/// metrics must agree to 1 %). The error is `e = actual − reference` (the sliding-mode
/// controller's e = p_m − p_des).
///
/// - `RmsError`: `sqrt(Σe²/N)` (paper A eq. 53); mergeable, so settled parts of
///   several holds pool into one figure.
/// - `ErrorStatistics`: RMSE, max |e| (and when), mean |e| over every sample added —
///   `rmse_total_*`, `max_abs_error_*`, and `rmse_mpa` for a continuous reference
///   (`ehb-pedal`).
/// - `StepResponseMetrics`: one step from `initial` to `target` at `t_step`, judged
///   over [t_step, t_end) with `u = (y − initial)/(target − initial)` the progress:
///   * `time_to_target()`  first time |u − 1| <= band (2 % of the step size), after
///     t_step; the crossing is interpolated linearly between samples;
///   * `settling_time()`   time from which it stays within the band up to the last
///     sample added;
///   * `rise_time_10_90()` first u >= 0.9 minus first u >= 0.1 (interpolated);
///   * `overshoot()`       max(0, max (y − target)·sgn(target − initial)) [signal
///     units], `overshoot_fraction()` the same over |target − initial|;
///   * `steady_state_error()` mean |y − target| over the last 20 % of the hold,
///     [t_end − 0.2·(t_end − t_step), t_end);
///   * `settled_rms()`     RMS of y − target from time_to_target on, to t_end —
///     paper A's step-test RMSE ("rmse_mpa" of `ehb-step`).
///   Figures that are not defined yet (target never reached, no sample in the window)
///   are NaN; `reached_target()` says which.
/// - `StepSequenceMetrics<T, MaxSteps>`: several such steps (a staircase, or the rise
///   and fall of a pulse) plus the whole-run statistics; `summary()` gives the §8
///   keys: worst time to target and rise time, largest overshoot, worst steady-state
///   error (NaN, with `all_steady_scored` false, if a hold's window had no sample),
///   pooled settled RMSE, total RMSE and max |e|.
///
/// @code
///   ehctl::metrics::StepSequenceMetrics<double, 8> m;
///   ehctl::metrics::add_staircase_steps(m, staircase, t_run_end);  // setup
///   for (...) m.add(t, p_des, p_actual);                            // every sample
///   const auto s = m.summary();  // s.rmse_settled / 1e6 is "rmse_mpa"
/// @endcode

#include <cmath>
#include <cstddef>
#include <limits>

#include "ehctl/core/status.hpp"
#include "ehctl/reference/staircase.hpp"

namespace ehctl::metrics {

template <typename T>
constexpr T not_a_number() {
  return std::numeric_limits<T>::quiet_NaN();
}

/// Root-mean-square error accumulator.
template <typename T>
class RmsError {
 public:
  void add(T reference, T actual) { add_error(actual - reference); }
  void add_error(T error) {
    const double e = double(error);
    sum_squared_ += e * e;
    ++count_;
  }
  /// Pool another accumulator's samples into this one.
  void merge(const RmsError& other) {
    sum_squared_ += other.sum_squared_;
    count_ += other.count_;
  }
  void reset() { *this = RmsError{}; }

  std::size_t count() const { return count_; }
  bool empty() const { return count_ == 0; }
  double sum_squared_error() const { return sum_squared_; }
  /// sqrt(Σe²/N) [signal units]; NaN when empty.
  T value() const {
    return count_ == 0 ? not_a_number<T>() : T(std::sqrt(sum_squared_ / double(count_)));
  }

 private:
  double sum_squared_ = 0.0;
  std::size_t count_ = 0;
};

/// RMSE, max |e| and mean |e| over every sample added.
template <typename T>
class ErrorStatistics {
 public:
  void add(T t, T reference, T actual) {
    const T e = actual - reference;
    rms_.add_error(e);
    const double abs_e = std::abs(double(e));
    sum_abs_ += abs_e;
    // `!(<=)` so a NaN error is reported rather than silently skipped.
    if (!(abs_e <= max_abs_)) {
      max_abs_ = abs_e;
      time_of_max_ = t;
    }
  }

  std::size_t count() const { return rms_.count(); }
  const RmsError<T>& rms() const { return rms_; }
  T rmse() const { return rms_.value(); }
  /// max |e| [signal units]; NaN when empty.
  T max_abs_error() const { return count() == 0 ? not_a_number<T>() : T(max_abs_); }
  T time_of_max_abs_error() const { return count() == 0 ? not_a_number<T>() : time_of_max_; }
  T mean_abs_error() const {
    return count() == 0 ? not_a_number<T>() : T(sum_abs_ / double(count()));
  }

 private:
  RmsError<T> rms_;
  double sum_abs_ = 0.0;
  double max_abs_ = -1.0;
  T time_of_max_ = T(0);
};

/// One step of a step test.
template <typename T>
struct StepSegment {
  T t_step = T(0);                   ///< step time [s]
  T initial = T(0);                  ///< level before the step [signal units]
  T target = T(1);                   ///< level after the step [signal units], != initial
  T t_end = T(1);                    ///< end of the hold (next step or end of run) [s], > t_step
  T band_fraction = T(0.02);         ///< target band, fraction of |target − initial|, (0, 1)
  T steady_state_fraction = T(0.2);  ///< final part of the hold for steady_state_error, (0, 1]

  Status validate() const {
    EHCTL_RETURN_IF_ERROR(check::finite(t_step, "t_step"));
    EHCTL_RETURN_IF_ERROR(check::finite(initial, "initial"));
    EHCTL_RETURN_IF_ERROR(check::finite(target, "target"));
    EHCTL_RETURN_IF_ERROR(check::finite(t_end, "t_end"));
    if (!(target != initial)) {
      return Status::error(StatusCode::kOutOfRange, "target", "must differ from initial");
    }
    if (!(t_end > t_step)) return Status::error(StatusCode::kOrdering, "t_end", "must be > t_step");
    if (!(band_fraction > T(0) && band_fraction < T(1))) {
      return Status::error(StatusCode::kOutOfRange, "band_fraction", "must be in (0, 1)");
    }
    if (!(steady_state_fraction > T(0) && steady_state_fraction <= T(1))) {
      return Status::error(StatusCode::kOutOfRange, "steady_state_fraction", "must be in (0, 1]");
    }
    return Status::ok();
  }
};

/// Response to one step; see the file comment for each figure.
template <typename T>
class StepResponseMetrics {
 public:
  explicit StepResponseMetrics(const StepSegment<T>& segment = StepSegment<T>{})
      : segment_(segment), status_(segment.validate()) {
    delta_ = segment_.target - segment_.initial;
    steady_start_ =
        segment_.t_end - segment_.steady_state_fraction * (segment_.t_end - segment_.t_step);
  }

  const StepSegment<T>& segment() const { return segment_; }
  Status status() const { return status_; }

  /// Sample of the actual value at t; ignored outside [t_step, t_end).
  void add(T t, T actual) {
    if (!status_ || !(t >= segment_.t_step) || !(t < segment_.t_end)) return;
    const T u = (actual - segment_.initial) / delta_;
    const T band = segment_.band_fraction;
    const bool in_band = std::abs(u - T(1)) <= band;

    if (!has_prev_) {
      if (u >= T(0.1)) t10_ = t;
      if (u >= T(0.9)) t90_ = t;
    } else {
      if (std::isnan(t10_) && u >= T(0.1)) t10_ = crossing(T(0.1), t, u);
      if (std::isnan(t90_) && u >= T(0.9)) t90_ = crossing(T(0.9), t, u);
    }
    if (in_band && !prev_in_band_) {
      // Entered the band: from below through 1 − band, from above through 1 + band.
      const T entry = !has_prev_ ? t : crossing(prev_u_ < T(1) ? T(1) - band : T(1) + band, t, u);
      if (std::isnan(t_reached_)) t_reached_ = entry;
      t_entered_ = entry;
    }
    prev_in_band_ = in_band;

    const T beyond = (actual - segment_.target) * (delta_ > T(0) ? T(1) : T(-1));
    if (!(beyond <= overshoot_)) overshoot_ = beyond;  // NaN is reported, not skipped
    if (!has_prev_ || u > peak_u_) {
      peak_u_ = u;
      peak_time_ = t;
    }

    const T e = actual - segment_.target;
    rms_.add_error(e);
    if (!std::isnan(t_reached_)) settled_rms_.add_error(e);
    if (t >= steady_start_) {
      steady_sum_abs_ += std::abs(double(e));
      ++steady_count_;
    }
    prev_t_ = t;
    prev_u_ = u;
    has_prev_ = true;
  }

  std::size_t samples() const { return rms_.count(); }
  bool reached_target() const { return !std::isnan(t_reached_); }
  /// [s] after t_step; NaN if the band was never entered.
  T time_to_target() const { return t_reached_ - segment_.t_step; }
  /// [s] after t_step; NaN if the last sample is outside the band.
  T settling_time() const {
    return prev_in_band_ ? t_entered_ - segment_.t_step : not_a_number<T>();
  }
  /// [s]; NaN until 90 % is reached.
  T rise_time_10_90() const { return t90_ - t10_; }
  /// [signal units], >= 0.
  T overshoot() const { return samples() == 0 ? not_a_number<T>() : overshoot_; }
  T overshoot_fraction() const { return overshoot() / std::abs(delta_); }
  /// Time [s after t_step] of the largest progress u (the overshoot peak).
  T peak_time() const { return samples() == 0 ? not_a_number<T>() : peak_time_ - segment_.t_step; }
  /// Whether a sample fell in the last steady_state_fraction of the hold (a HIL run
  /// scores only the ticks whose command arrived, so a window can stay empty).
  bool steady_state_scored() const { return steady_count_ > 0; }
  /// Mean |y − target| over the last steady_state_fraction of the hold; NaN if no sample there.
  T steady_state_error() const {
    return steady_count_ == 0 ? not_a_number<T>() : T(steady_sum_abs_ / double(steady_count_));
  }
  /// y − target from time_to_target to t_end.
  const RmsError<T>& settled_rms() const { return settled_rms_; }
  /// y − target over the whole hold.
  const RmsError<T>& rms() const { return rms_; }

 private:
  // Linear interpolation of the time where u crossed `level` between the previous
  // sample and (t, u); falls back to t when the two are equal.
  T crossing(T level, T t, T u) const {
    const T du = u - prev_u_;
    if (!(std::abs(du) > T(0))) return t;
    const T fraction = (level - prev_u_) / du;
    if (!(fraction >= T(0) && fraction <= T(1))) return t;
    return prev_t_ + fraction * (t - prev_t_);
  }

  StepSegment<T> segment_;
  Status status_;
  T delta_ = T(1);
  T steady_start_ = T(0);
  bool has_prev_ = false;
  bool prev_in_band_ = false;
  T prev_t_ = T(0);
  T prev_u_ = T(0);
  T t10_ = not_a_number<T>();
  T t90_ = not_a_number<T>();
  T t_reached_ = not_a_number<T>();
  T t_entered_ = not_a_number<T>();
  T overshoot_ = T(0);
  T peak_u_ = T(0);
  T peak_time_ = T(0);
  RmsError<T> rms_;
  RmsError<T> settled_rms_;
  double steady_sum_abs_ = 0.0;
  std::size_t steady_count_ = 0;
};

/// The step-test figures of docs/interfaces.md; divide by 1e6 for the `_mpa` keys.
template <typename T>
struct StepSummary {
  std::size_t steps = 0;
  bool all_reached = false;                  ///< every step entered its band
  T rmse_settled = not_a_number<T>();        ///< pooled settled_rms of every step ("rmse_mpa")
  T rmse_total = not_a_number<T>();          ///< every sample vs the reference ("rmse_total_mpa")
  T max_abs_error = not_a_number<T>();       ///< every sample ("max_abs_error_mpa")
  T time_to_target = not_a_number<T>();      ///< worst step; NaN if one never arrived
  T rise_time_10_90 = not_a_number<T>();     ///< worst step; NaN if one never reached 90 %
  T overshoot = not_a_number<T>();           ///< largest over steps [signal units]
  bool all_steady_scored = false;            ///< every step had a sample in its steady window
  T steady_state_error = not_a_number<T>();  ///< worst step; NaN if a window had no sample
};

/// A fixed number of steps judged together, plus whole-run error statistics.
template <typename T, std::size_t MaxSteps>
class StepSequenceMetrics {
 public:
  /// Setup: register one step. Errors: the segment's own validation, or "steps"
  /// kOutOfRange when MaxSteps are already registered.
  Status add_step(const StepSegment<T>& segment) {
    EHCTL_RETURN_IF_ERROR(segment.validate());
    if (count_ >= MaxSteps) {
      return Status::error(StatusCode::kOutOfRange, "steps", "more steps than MaxSteps");
    }
    steps_[count_++] = StepResponseMetrics<T>(segment);
    return Status::ok();
  }

  /// Every sample of the run; each step looks only at its own window.
  void add(T t, T reference, T actual) {
    total_.add(t, reference, actual);
    for (std::size_t i = 0; i < count_; ++i) steps_[i].add(t, actual);
  }

  std::size_t step_count() const { return count_; }
  const StepResponseMetrics<T>& step(std::size_t i) const { return steps_[i]; }
  const ErrorStatistics<T>& total() const { return total_; }

  StepSummary<T> summary() const {
    StepSummary<T> s;
    s.steps = count_;
    s.rmse_total = total_.rmse();
    s.max_abs_error = total_.max_abs_error();
    if (count_ == 0) return s;
    RmsError<T> settled;
    bool all_reached = true, all_risen = true, all_steady = true;
    T worst_ttt = T(0), worst_rise = T(0), worst_over = T(0), worst_sse = T(0);
    for (std::size_t i = 0; i < count_; ++i) {
      const auto& m = steps_[i];
      settled.merge(m.settled_rms());
      if (!m.reached_target())
        all_reached = false;
      else if (m.time_to_target() > worst_ttt)
        worst_ttt = m.time_to_target();
      const T rise = m.rise_time_10_90();
      if (std::isnan(rise))
        all_risen = false;
      else if (rise > worst_rise)
        worst_rise = rise;
      if (!(m.overshoot() <= worst_over)) worst_over = m.overshoot();
      if (!m.steady_state_scored())
        all_steady = false;
      else if (!(m.steady_state_error() <= worst_sse))  // NaN is reported, not skipped
        worst_sse = m.steady_state_error();
    }
    s.all_reached = all_reached;
    s.rmse_settled = settled.value();
    s.time_to_target = all_reached ? worst_ttt : not_a_number<T>();
    s.rise_time_10_90 = all_risen ? worst_rise : not_a_number<T>();
    s.overshoot = worst_over;
    s.all_steady_scored = all_steady;
    s.steady_state_error = all_steady ? worst_sse : not_a_number<T>();
    return s;
  }

 private:
  StepResponseMetrics<T> steps_[MaxSteps];
  std::size_t count_ = 0;
  ErrorStatistics<T> total_;
};

/// Register every step of a staircase: step i is judged until step i+1, the last
/// until `t_run_end`.
template <typename T, std::size_t MaxSteps>
Status add_staircase_steps(StepSequenceMetrics<T, MaxSteps>& metrics,
                           const reference::Staircase<T>& staircase, T t_run_end,
                           T band_fraction = T(0.02), T steady_state_fraction = T(0.2)) {
  EHCTL_RETURN_IF_ERROR(staircase.validate());
  for (int i = 0; i < staircase.step_count(); ++i) {
    StepSegment<T> seg;
    seg.t_step = staircase.step_time(i);
    seg.initial = staircase.value_before(i);
    seg.target = staircase.value_after(i);
    seg.t_end = i + 1 < staircase.step_count() ? staircase.step_time(i + 1) : t_run_end;
    seg.band_fraction = band_fraction;
    seg.steady_state_fraction = steady_state_fraction;
    EHCTL_RETURN_IF_ERROR(metrics.add_step(seg));
  }
  return Status::ok();
}

}  // namespace ehctl::metrics
