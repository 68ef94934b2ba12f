// `ehctl identify ps-curve`'s experiment on the default brake recovers the brake's
// own P–S characteristic: the idle stroke its geometry gives (pedal-cylinder port +
// master port + pad clearance) within 0.1 mm, and the backup relation's pressure
// (integrated from the parts' static equations, ehb_backup_relation.hpp) within 2 %.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "ehctl/control/pressure_map.hpp"
#include "ehctl/plant/ehb_backup_relation.hpp"
#include "sim/ehb_ps_curve.hpp"
#include "sim/ehb_scenario.hpp"

namespace {

TEST(PsCurveIdentification, RecoversTheIdleStrokeAndTheQuadraticOfThePlant) {
  const ehctl::sim::EhbScenarioOptions o;
  const auto plant = ehctl::sim::make_ehb_plant(o);
  const auto r = ehctl::sim::measure_ps_curve(plant, o.controller.map);
  ASSERT_TRUE(r.fit.status) << r.fit.status.field() << ": " << r.fit.status.rule();
  EXPECT_NEAR(r.fit.params.idle_stroke, o.plant.push_rod_idle_stroke(), 0.1e-3);

  const ehctl::control::PressureMapd map(r.fit.params);
  const ehctl::plant::EhbBackupRelation<double> relation(o.plant);
  const double p_top = *std::max_element(r.master_pressure_pa.begin(), r.master_pressure_pa.end());
  ASSERT_GT(p_top, 6e6);  // the driver's push reaches a useful range
  int checked = 0;
  for (double p = 1e6; p <= 0.95 * p_top; p += 0.5e6) {
    const double x = relation.at_pressure(p).push_rod_stroke;
    EXPECT_NEAR(map.pressure_from_push_rod(x), p, 0.02 * p) << "at " << x * 1e3 << " mm";
    ++checked;
  }
  EXPECT_GE(checked, 10);
}

TEST(PsCurveIdentification, TheControllerUsesTheMeasuredMap) {
  ehctl::sim::EhbScenarioOptions o;
  o.plant.circuits[0].pad_clearance *= 2.0;  // another brake: a longer idle stroke
  const auto chain = ehctl::sim::make_ehb_controller<double>(o);
  EXPECT_NEAR(chain.params().map.idle_stroke, o.plant.push_rod_idle_stroke(), 0.1e-3);
  EXPECT_GT(o.plant.push_rod_idle_stroke(), 4e-3);
}

}  // namespace
