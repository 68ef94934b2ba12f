// The generated calibrations (`ehctl params ehb|ehs --emit-c`, compiled in here as the
// firmware compiles them) give the same controller as the in-process setup of
// `ehctl sim --scalar float`: the same outputs for the same inputs, bit for bit, over
// closed-loop EHB runs and a long EHS input sequence.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "commands/ehs_compensator.hpp"
#include "ecu_calibration.hpp"
#include "ehb_calibration.hpp"
#include "ehs_calibration.hpp"
#include "ehctl/core/random.hpp"
#include "errors.hpp"
#include "scenario_choice.hpp"

namespace {

using namespace ehctl;

bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

sim::EhbScenarioOptions ehb_options(const std::string& scenario) {
  return cli::ehb_scenario_options(cli::pil_scenario_choice(scenario, ""), {}, 1,
                                   sim::Scalar::kFloat);
}

template <typename Chain>
Chain ehb_from_calibration() {
  const auto c = ehb_calibration::calibration<Chain>();
  return Chain(c.params, friction::FourLine<float>(c.compensator),
               typename Chain::PedalGain(c.pedal_gain[0], c.pedal_gain[1]));
}

// The host chain drives the plant; both calibrated chains (with the fuzzy controller,
// and without it as in the ehb_smc image) see the same samples.
void expect_same_ehb_run(const std::string& scenario) {
  using Full = control::EhbPressureController<float>;
  using Image = control::EhbPressureController<float, friction::FourLine<float>,
                                               control::EhbNoFuzzyPressure<float>>;
  const auto o = ehb_options(scenario);
  const auto host = sim::make_ehb_controller<float>(o);
  const Full full = ehb_from_calibration<Full>();
  const Image image = ehb_from_calibration<Image>();
  ASSERT_TRUE(full.status()) << full.status().field() << ": " << full.status().rule();
  ASSERT_TRUE(image.status()) << image.status().field() << ": " << image.status().rule();
  EXPECT_TRUE(same_bits(host.pedal_filter().gain()(0), image.pedal_filter().gain()(0)));
  EXPECT_TRUE(same_bits(host.pedal_filter().gain()(1), image.pedal_filter().gain()(1)));

  const auto plant = sim::make_ehb_plant(o);
  plant::EhbSensors<double> sensors(o.sensors, o.seed);
  auto ps = plant.initial_state();
  auto hs = host.initial_state();
  auto fs = full.initial_state();
  auto is = image.initial_state();
  const auto ticks = static_cast<int>(std::lround(sim::ehb_scenario_duration(scenario) / 1e-3));
  int nonzero = 0;
  for (int k = 0; k < ticks; ++k) {
    const auto ref = sim::ehb_reference(scenario, k * 1e-3);
    const auto m = sensors.sample(ps, ref.pedal_stroke_m, o.plant.circuit_count);
    const auto in = sim::ehb_controller_input<float>(ref, m);
    const auto ho = host.step(hs, in);
    const float th = ho.command;
    typename Full::Input fin;
    std::memcpy(&fin, &in, sizeof in);  // the same struct layout, another class template
    typename Image::Input iin;
    iin.source = in.source;
    iin.pressure_request = in.pressure_request;
    iin.pedal_angle = in.pedal_angle;
    iin.encoder_counts = in.encoder_counts;
    iin.master_pressure = in.master_pressure;
    const float tf = full.step(fs, fin).command;
    const auto io = image.step(is, iin);
    const float ti = io.command;
    ASSERT_TRUE(same_bits(th, tf)) << scenario << " tick " << k << ": " << th << " vs " << tf;
    ASSERT_TRUE(same_bits(th, ti)) << scenario << " tick " << k << ": " << th << " vs " << ti;
    ASSERT_TRUE(same_bits(ho.reference, io.reference)) << scenario << " tick " << k;
    ASSERT_TRUE(same_bits(ho.estimate, io.estimate)) << scenario << " tick " << k;
    nonzero += th != 0.0f;
    plant::EhbInput<double> u;
    u.motor_torque = double(th);
    u.push_rod_stroke = plant.params().push_rod_stroke(ref.pedal_stroke_m);
    plant.step(ps, u, 1e-3);
  }
  EXPECT_GT(nonzero, ticks / 2) << "the run must exercise the controller";
}

TEST(EcuCalibration, EhbPedalSameControllerBitForBit) { expect_same_ehb_run("ehb-pedal"); }
TEST(EcuCalibration, EhbRectSameControllerBitForBit) { expect_same_ehb_run("ehb-rect"); }
TEST(EcuCalibration, EhbStepSameControllerBitForBit) { expect_same_ehb_run("ehb-step"); }

// The image's chain as ehs_fuzzy.cpp builds it: the fuzzy modules from the
// calibration's tables (a constant expression there, in flash), no fuzzy setup.
control::CompiledEhsForceController<float> ehs_from_calibration() {
  using Image = control::CompiledEhsForceController<float>;
  static constexpr auto c = ehs_calibration::calibration<Image>();
  return Image(c.params, c.friction_module, c.pd_module);
}

TEST(EcuCalibration, EhsFuzzySameControllerBitForBit) {
  // The host chain as `ehctl sim ehs-sine --scalar float --controller fuzzy
  // --friction-comp steady` builds it: with the compensator identified on the rig.
  auto o = cli::ehs_scenario_options(cli::pil_scenario_choice("ehs-sine", ""), {}, 1,
                                     sim::Scalar::kFloat);
  const auto table2 = o.controller.compensator.negative.f_c;
  cli::use_rig_ehs_compensator(o, {}, "");
  ASSERT_NE(o.controller.compensator.negative.f_c, table2) << "identified, not paper B's Table 2";
  const auto host = sim::make_ehs_controller<float>(o);
  const auto image = ehs_from_calibration();
  ASSERT_TRUE(host.fuzzy().friction_module().fast_rules());
  ASSERT_TRUE(image.status()) << image.status().field() << ": " << image.status().rule();
  EXPECT_EQ(image.params().type, control::EhsControllerType::kFuzzy);
  EXPECT_EQ(image.params().compensation, control::EhsFrictionCompensation::kSteady);
  const float dt = ehs_calibration::calibration().sample_time;
  EXPECT_EQ(dt, 1e-3f);
  auto hs = host.initial_state();
  auto is = image.initial_state();
  // A force sine with noise on the pressures and a creeping, reversing position: the
  // fuzzy tables, the steady LuGre estimate in both directions and the feed-forward;
  // then force steps past both modules' universes (clamped inputs, saturated tables)
  // and a few non-finite samples (the held command).
  Random rng(7);
  int saturated = 0, faults = 0;
  for (int k = 0; k < 16000; ++k) {
    const double t = k * 1e-3;
    control::EhsForceController<float>::Input in;
    in.force_command = float(1500 + 1500 * std::sin(2 * M_PI * 0.5 * t));
    in.force_command_rate = float(1500 * 2 * M_PI * 0.5 * std::cos(2 * M_PI * 0.5 * t));
    in.p1 = float(4e6 + 2e6 * std::sin(2 * M_PI * 0.5 * t - 0.2) + 2e4 * rng.gaussian());
    in.p2 = float(1e6 + 2e4 * rng.gaussian());
    in.supply_pressure = float(9e6 + 1e4 * rng.gaussian());
    in.position = float(1e-5 * std::floor(0.002 * std::sin(2 * M_PI * 0.5 * t) / 1e-5));
    if (k >= 12000) {  // ±8 kN steps every 0.25 s against the same pressures
      in.force_command = float(((k / 250) % 2 ? 8000 : -8000) + 50 * rng.gaussian());
      in.force_command_rate = 0;
    }
    if (k % 997 == 500) in.p1 = std::numeric_limits<float>::quiet_NaN();
    in.dt = dt;
    const auto uh = host.step(hs, in);
    const auto ui = image.step(is, in);
    ASSERT_TRUE(same_bits(uh.command, ui.command))
        << "tick " << k << ": " << uh.command << " vs " << ui.command;
    ASSERT_TRUE(same_bits(uh.estimate, ui.estimate)) << "tick " << k;
    ASSERT_EQ(uh.fault, ui.fault) << "tick " << k;
    saturated += std::fabs(uh.command) == 1.0f;
    faults += uh.fault;
  }
  EXPECT_GT(saturated, 100) << "the steps must drive the tables into saturation";
  EXPECT_EQ(faults, 16);
  EXPECT_EQ(hs.fault_count, is.fault_count);
}

TEST(EcuCalibration, ChainWithoutFuzzyRefusesTheFuzzyController) {
  using Image = control::EhbPressureController<float, friction::FourLine<float>,
                                               control::EhbNoFuzzyPressure<float>>;
  auto c = ehb_calibration::calibration<Image>();
  c.params.controller = control::EhbControllerType::kFuzzy;
  const Image chain(c.params, friction::FourLine<float>(c.compensator),
                    Image::PedalGain(c.pedal_gain[0], c.pedal_gain[1]));
  ASSERT_FALSE(chain.status());
  EXPECT_STREQ(chain.status().field(), "controller");
  c.params.controller = control::EhbControllerType::kPid;  // PID stays available
  const Image pid(c.params, friction::FourLine<float>(c.compensator),
                  Image::PedalGain(c.pedal_gain[0], c.pedal_gain[1]));
  EXPECT_TRUE(pid.status());
}

TEST(EcuCalibration, NonFiniteGainIsRefused) {
  using Chain = control::EhbPressureController<float>;
  const auto c = ehb_calibration::calibration<Chain>();
  const Chain chain(c.params, friction::FourLine<float>(c.compensator),
                    Chain::PedalGain(c.pedal_gain[0], std::numeric_limits<float>::quiet_NaN()));
  ASSERT_FALSE(chain.status());
  EXPECT_STREQ(chain.status().field(), "K");
}

TEST(EcuCalibration, IdFollowsTheParameters) {
  cli::ParamOptions changed;
  changed.sets.push_back("controller.pedal.lambda=16");
  const auto a = cli::ecu_calibration_header("ehb", {});
  const auto b = cli::ecu_calibration_header("ehb", changed);
  EXPECT_EQ(a.id, ehb_calibration::kCalibrationId) << "the compiled-in header is the default";
  EXPECT_NE(a.id, b.id);
  EXPECT_NE(a.text, b.text);
}

TEST(EcuCalibration, OnlyEhbAndEhsHaveImages) {
  EXPECT_THROW(cli::ecu_calibration_header("friction", {}), cli::InputError);
}

}  // namespace
