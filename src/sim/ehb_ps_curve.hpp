#pragma once
// The P–S experiment of `ehctl identify ps-curve` (paper A §4.2, Fig. 7) on the
// simulated brake: backup braking (motor off, NO valve open), the driver's foot
// pushes the rod slowly; master pressure against push-rod stroke, one sample per
// 1 ms tick; then fit_pressure_map_with_idle() finds the idle stroke and the
// quadratic. The controller's desired-pressure map is this fit.
#include <vector>

#include "ehctl/control/pressure_map.hpp"
#include "ehctl/plant/ehb_actuator_friction.hpp"
#include "ehctl/plant/ehb_plant.hpp"

namespace ehctl::sim {

struct PsCurveExperiment {
  double ramp_rate = 2e-3;        ///< foot's push-rod speed [m/s]: quasi-static
  double final_stroke = 16e-3;    ///< where the ramp ends [m] (or the driver's push runs out)
  double fit_min_pressure = 0.5e6;  ///< fitted from here [Pa]: above the pads' contact knee
  /// Fitted up to this fraction of the highest pressure reached: the samples where the
  /// driver's push has run out (F_max) pile up at the top and are left out.
  double fit_max_fraction = 0.98;
};

struct PsCurveResult {
  std::vector<double> t_s, push_rod_stroke_m, master_pressure_pa;
  control::PressureMapIdleFit<double> fit;
};

/// Runs the experiment on `plant` and fits the map; `base` gives the pedal ratio and
/// p_max the fit keeps.
PsCurveResult measure_ps_curve(const plant::EhbPlant<double, plant::EhbTrueFriction<double>>& plant,
                               const control::PressureMapParams<double>& base,
                               const PsCurveExperiment& experiment = {});

}  // namespace ehctl::sim
