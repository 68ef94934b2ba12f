// design_smc against gains computed by hand from the procedure in smc_design.hpp.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "ehctl/control/smc_design.hpp"

namespace {

using ehctl::control::design_smc;
using ehctl::control::SmcDesignModel;
using ehctl::control::SmcDesignSpec;

SmcDesignSpec<double> spec() {
  SmcDesignSpec<double> s;
  s.bandwidth = 50;
  s.pressure_noise = 1e4;
  s.speed_noise = 0.5;
  s.friction_bound = 0.2;
  s.switching_margin = 1.25;
  s.torque_noise_limit = 0.05;
  s.sample_time = 1e-3;
  s.max_rate_per_sample = 0.2;
  s.switching_share = 0.5;
  return s;
}

TEST(SmcDesign, NoiseLimitedGainsByHand) {
  const SmcDesignModel<double> model{2e-4, 4e5};
  const auto d = design_smc(model, spec());
  ASSERT_TRUE(d.status);
  // σ_s = sqrt((50·1e4)² + (4e5·0.5)²) = sqrt(2.5e11 + 4e10) = 538516.48 Pa/s
  // floor = J·λ·σ_ω = 2e-4·50·0.5 = 5e-3 N·m
  // r = K_h/(J·σ_s)·sqrt(0.05² − 0.005²) = 4e5/107.7033·0.0497494 = 184.7645 1/s (< 200)
  // K = 1.25·0.2 = 0.25 N·m; Φ = K·K_h/(J·0.5·r) = 1e5/0.01847645 = 5.412294e6 Pa/s
  // η = 0.5·r = 92.3823 1/s
  EXPECT_DOUBLE_EQ(d.lambda, 50.0);
  EXPECT_NEAR(d.total_rate, 184.7645, 1e-3);
  EXPECT_FALSE(d.rate_capped);
  EXPECT_DOUBLE_EQ(d.switching_gain, 0.25);
  EXPECT_NEAR(d.boundary_layer, 5.412294e6, 5.0);
  EXPECT_NEAR(d.reaching_rate, 92.3823, 1e-3);
  // The whole budget is used: sqrt(((J/K_h)·r·σ_s)² + floor²) = 0.05.
  EXPECT_NEAR(d.torque_noise, 0.05, 1e-12);
  // Steady error per N·m of friction error: K_h/(J·λ·r) = 4e5/(2e-4·50·184.7645)
  // = 4e5/1.8476453 = 216491.8 Pa/(N·m).
  EXPECT_NEAR(d.error_per_friction, 216491.8, 0.2);
}

TEST(SmcDesign, QuietSensorsHitTheSampleRateCap) {
  const SmcDesignModel<double> model{2e-4, 4e5};
  auto s = spec();
  s.pressure_noise = 0;
  s.speed_noise = 0;
  const auto d = design_smc(model, s);
  ASSERT_TRUE(d.status);
  // r = 0.2 / 1e-3 = 200; Φ = 0.25·4e5/(2e-4·0.5·200) = 1e5/0.02 = 5e6; η = 100.
  EXPECT_TRUE(d.rate_capped);
  EXPECT_DOUBLE_EQ(d.total_rate, 200.0);
  EXPECT_DOUBLE_EQ(d.boundary_layer, 5e6);
  EXPECT_DOUBLE_EQ(d.reaching_rate, 100.0);
}

TEST(SmcDesign, ImpossibleSpecsNameTheirField) {
  const SmcDesignModel<double> model{2e-4, 4e5};
  auto s = spec();
  s.torque_noise_limit = 0.004;  // below the floor J·λ·σ_ω = 0.005
  EXPECT_EQ(std::string(design_smc(model, s).status.field()), "torque_noise_limit");
  s = spec();
  s.switching_margin = 1.0;  // K > Γ0 needs a margin above 1
  EXPECT_EQ(std::string(design_smc(model, s).status.field()), "switching_margin");
  s = spec();
  s.bandwidth = 300;  // λ·Ts = 0.3 > 0.2
  EXPECT_EQ(std::string(design_smc(model, s).status.field()), "bandwidth");
}

TEST(SmcDesign, EncoderSpeedNoiseByHand) {
  // q = 2π/4096 = 1.53398e-3 rad; difference variance 2q²/12/Ts² = 0.392181 (rad/s)²;
  // a = 1e-3/3e-3 = 1/3 passes a/(2 − a) = 0.2 of it: sqrt(0.0784362) = 0.280065 rad/s.
  EXPECT_NEAR(ehctl::control::encoder_speed_noise(2 * M_PI / 4096, 1e-3, 2e-3), 0.280065, 1e-6);
}

}  // namespace
