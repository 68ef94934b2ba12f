#pragma once
// Figures of an EHS trace that `ehctl reproduce ehs` reports beside the scenario's
// metrics: the ripple of the pressure force (in the holds of a square command, or over
// a whole run), the share of ticks with the valve at its limit and the count of
// velocity reversals.
#include "sim/ehs_scenario.hpp"

namespace ehctl::sim {

/// Ripple of the true pressure force (p1 − p2)·A in the holds of a square command
/// whose level changes every `half_period_s` (from t = 0): the force minus its
/// centred moving average over `2·half_window + 1` samples (a high-pass that keeps the
/// ≈ 100–150 Hz hydraulic mode and removes the slow wander), rms over the samples at
/// least `settle_s` after a change whose whole window lies inside the same hold (a
/// window reaching across the next change would score the step as ripple).
/// NaN when no sample qualifies. Samples are taken as evenly spaced from t_s[0].
double ehs_hold_ripple_n(const EhsTrace& trace, double area_m2, double half_period_s,
                         double settle_s = 1.0, int half_window = 10);

/// The same ripple over the whole run from `settle_s` on (one hold as long as the run).
double ehs_force_ripple_n(const EhsTrace& trace, double area_m2, double settle_s = 1.0,
                          int half_window = 10);

/// Share of the samples from `settle_s` on whose valve command is at ±`limit` (the
/// controllers' output range is ±1), in [0, 1]; NaN when no sample qualifies.
double ehs_valve_at_limit_share(const EhsTrace& trace, double settle_s = 1.0, double limit = 1.0);

/// Sign changes of the piston velocity, counting only swings beyond ±`threshold_m_s`
/// (sensor-noise dither in pre-sliding does not count).
int ehs_velocity_reversals(const EhsTrace& trace, double threshold_m_s = 1e-3);

}  // namespace ehctl::sim
