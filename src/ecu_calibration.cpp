#include "ecu_calibration.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "ehctl/control/fuzzy/partition_engine.hpp"
#include "ehctl/core/crc.hpp"
#include "commands/ehs_compensator.hpp"
#include "csv.hpp"
#include "errors.hpp"
#include "scenario_choice.hpp"

namespace ehctl::cli {
namespace {

// Writes `target = value;` lines; floats as hexadecimal literals, which read back
// bit for bit (a float widened to double is exact, %a prints it exactly).
class Assignments {
 public:
  void f(const std::string& target, float value) { line(target, literal(target, value)); }
  void b(const std::string& target, bool value) { line(target, value ? "true" : "false"); }
  void i(const std::string& target, unsigned long long value) {
    line(target, std::to_string(value));
  }
  /// A term from its factory, which computes the inverse edge widths from the corners
  /// in float, as it did here.
  void term(const std::string& target, const control::fuzzy::Term<float>& t) {
    const bool triangle = t.shape() == control::fuzzy::TermShape::kTriangle;
    if (!t.piecewise_linear() || (triangle && t.b() != t.c()))
      throw InputError(target + ": only trimf / trapmf terms go into a calibration");
    std::string call = std::string("ehctl::control::fuzzy::Term<float>::") +
                       (triangle ? "triangle(" : "trapezoid(") + literal(target, t.a()) + ", " +
                       literal(target, t.b()) + ", ";
    if (!triangle) call += literal(target, t.c()) + ", ";
    line(target, call + literal(target, t.d()) + ")");
  }
  template <typename Enum>
  void e(const std::string& target, Enum value, const char* type) {
    line(target, std::string("static_cast<") + type + ">(" +
                     std::to_string(static_cast<int>(value)) + ")");
  }
  const std::string& text() const { return text_; }

  /// Every leaf of `object`'s field list has one line below `target` (`target.x`,
  /// `target[i]`): a struct that gains a field fails here, instead of the ECU image
  /// silently keeping that field's default whatever --params says.
  template <class P>
  void expect_all_fields(const std::string& target, const P& object) const {
    int lines = 0;
    for (const auto& t : targets_)
      if (t.size() > target.size() && t.compare(0, target.size(), target) == 0 &&
          (t[target.size()] == '.' || t[target.size()] == '['))
        ++lines;
    const int fields = field_count(object);
    if (lines != fields)
      throw std::logic_error("--emit-c: " + target + " has " + std::to_string(lines) +
                             " values, its field list " + std::to_string(fields) +
                             " (src/ecu_calibration.cpp misses a field)");
  }

 private:
  static std::string literal(const std::string& target, float value) {
    char text[48];
    if (std::isinf(value))
      std::snprintf(text, sizeof text, "%sstd::numeric_limits<float>::infinity()",
                    value < 0 ? "-" : "");
    else if (std::isnan(value))
      throw InputError(target + ": not a number, no calibration can hold it");
    else
      std::snprintf(text, sizeof text, "%af", double(value));
    return text;
  }
  void line(const std::string& target, const std::string& value) {
    text_ += "  " + target + " = " + value + ";\n";
    targets_.push_back(target);
  }
  std::string text_;
  std::vector<std::string> targets_;
};

void pid(Assignments& a, const std::string& p, const control::Pid<float>::Params& q) {
  a.f(p + ".kp", q.kp);
  a.f(p + ".ki", q.ki);
  a.f(p + ".kd", q.kd);
  a.f(p + ".derivative_filter", q.derivative_filter);
  a.f(p + ".output_min", q.output_min);
  a.f(p + ".output_max", q.output_max);
  a.e(p + ".anti_windup", q.anti_windup, "ehctl::control::AntiWindup");
  a.f(p + ".tracking_time", q.tracking_time);
}

template <typename SmcParams>
void ehb_smc(Assignments& a, const std::string& p, const SmcParams& q) {
  a.f(p + ".inertia", q.inertia);
  a.f(p + ".damping", q.damping);
  a.f(p + ".hydraulic_gain", q.hydraulic_gain);
  a.f(p + ".load_torque_per_pa", q.load_torque_per_pa);
  a.f(p + ".back_drive_torque_per_pa", q.back_drive_torque_per_pa);
  a.f(p + ".stroke_per_rad", q.stroke_per_rad);
  a.f(p + ".lambda", q.lambda);
  a.f(p + ".reaching_rate", q.reaching_rate);
  a.f(p + ".switching_gain", q.switching_gain);
  a.f(p + ".boundary_layer", q.boundary_layer);
  a.f(p + ".torque_limit", q.torque_limit);
  a.f(p + ".rest_speed", q.rest_speed);
  a.f(p + ".rest_speed_band", q.rest_speed_band);
  a.b(p + ".friction_compensation", q.friction_compensation);
}

void four_line_branch(Assignments& a, const std::string& p,
                      const friction::FourLineBranch<float>& q) {
  a.f(p + ".f_zero", q.f_zero);
  a.f(p + ".v_min", q.v_min);
  a.f(p + ".f_min", q.f_min);
  a.f(p + ".v_max", q.v_max);
  a.f(p + ".f_max", q.f_max);
}

void lugre_branch(Assignments& a, const std::string& p,
                  const friction::LugreParams<float>::Branch& q) {
  a.f(p + ".f_c", q.f_c);
  a.f(p + ".f_s", q.f_s);
  a.f(p + ".v_s", q.v_s);
  a.f(p + ".sigma0", q.sigma0);
  a.f(p + ".sigma1", q.sigma1);
  a.f(p + ".sigma2", q.sigma2);
}

using FuzzyModule = control::fuzzy::PartitionEngine<float, 7>;

void overlap(Assignments& a, const std::string& p, const FuzzyModule::Centroid::Overlap& o) {
  a.f(p + ".a", o.a);
  a.f(p + ".width", o.width);
  a.f(p + ".sum", o.sum);
  a.f(p + ".fall", o.fall);
  a.f(p + ".rise", o.rise);
  a.f(p + ".apex", o.apex);
  a.f(p + ".a0", o.a0);
  a.f(p + ".a1", o.a1);
  a.f(p + ".m0", o.m0);
  a.f(p + ".m1", o.m1);
  a.f(p + ".m2", o.m2);
  a.i(p + ".left", o.left);
  a.i(p + ".right", o.right);
  a.i(p + ".middle", o.middle);
}

std::string at(const std::string& p, std::size_t i) { return p + "[" + std::to_string(i) + "]"; }

// One fuzzy module's precomputed tables (fuzzy/partition_engine.hpp), every field.
void fuzzy_module(Assignments& a, const std::string& p, const FuzzyModule::Tables& t) {
  for (std::size_t i = 0; i < 2; ++i) {
    a.f(at(p + ".input_minimum", i), t.input_minimum[i]);
    a.f(at(p + ".input_maximum", i), t.input_maximum[i]);
  }
  a.f(p + ".fallback", t.fallback);
  a.e(p + ".conjunction", t.conjunction, "ehctl::control::fuzzy::TNorm");
  const auto& r = t.rules;
  a.i(p + ".rules.window", r.window);
  a.i(p + ".rules.outputs", r.outputs);
  for (std::size_t i = 0; i < r.inputs.size(); ++i) {
    const std::string q = at(p + ".rules.inputs", i);
    const auto& in = r.inputs[i];
    for (std::size_t s = 0; s < in.foot.size(); ++s) {
      a.f(at(q + ".foot", s), in.foot[s]);
      a.term(at(q + ".term", s), in.term[s]);
      a.i(at(q + ".original", s), in.original[s]);
    }
    a.i(q + ".last_first", in.last_first);
  }
  for (std::size_t k = 0; k < r.cells.size(); ++k) {
    a.i(at(p + ".rules.cells", k) + ".term[0]", r.cells[k].term[0]);
    a.f(at(p + ".rules.cells", k) + ".weight[0]", r.cells[k].weight[0]);
  }
  const auto& c = t.centroid;
  for (std::size_t k = 0; k < c.term_a0.size(); ++k) {
    a.f(at(p + ".centroid.term_a0", k), c.term_a0[k]);
    a.f(at(p + ".centroid.term_a1", k), c.term_a1[k]);
    a.f(at(p + ".centroid.term_m0", k), c.term_m0[k]);
    a.f(at(p + ".centroid.term_m1", k), c.term_m1[k]);
    a.f(at(p + ".centroid.term_m2", k), c.term_m2[k]);
  }
  for (std::size_t i = 0; i < c.pair_count; ++i) overlap(a, at(p + ".centroid.pair", i), c.pair[i]);
  for (std::size_t i = 0; i < c.triple_count; ++i)
    overlap(a, at(p + ".centroid.triple", i), c.triple[i]);
  a.i(p + ".centroid.count", c.count);
  a.i(p + ".centroid.pair_count", c.pair_count);
  a.i(p + ".centroid.triple_count", c.triple_count);
  a.f(p + ".centroid.center", c.center);
  a.b(p + ".centroid.product", c.product);
  a.b(p + ".centroid.valid", c.valid);
}

// The tables of a module the host built; the image runs only the engine's fast path.
FuzzyModule::Tables fuzzy_tables(const control::FuzzyFrictionController<float>::Engine& engine,
                                 const char* module) {
  FuzzyModule::Tables t;
  if (!FuzzyModule::tables_of(engine, t))
    throw InputError(std::string("--emit-c: the fuzzy ") + module +
                     " module does not take the engine's fast path (a partition of triangles; "
                     "see fuzzy/partition_engine.hpp), the only one the ECU image runs");
  return t;
}

CalibrationHeader header(const char* what, const char* command, const char* name_space,
                         const char* includes,
                         const std::string& declarations, const std::string& function_head,
                         const Assignments& values) {
  const std::string& body = values.text();
  CalibrationHeader out;
  out.id = crc16_ccitt(reinterpret_cast<const std::uint8_t*>(body.data()), body.size());
  char id[8];
  std::snprintf(id, sizeof id, "0x%04X", unsigned(out.id));
  std::ostringstream h;
  h << "// Generated by `" << command << "`: " << what << ".\n"
    << "// Computed on the host (setup in double where the library does it there), so the\n"
    << "// firmware runs no setup. Regenerate instead of editing.\n"
    << "#pragma once\n#include <cstdint>\n#include <limits>\n\n"
    << includes << "\nnamespace " << name_space << " {\n\n"
    << "/// CRC-16/CCITT of the assignments below.\n"
    << "inline constexpr std::uint16_t kCalibrationId = " << id << ";\n\n"
    << declarations << "\n"
    << function_head << " {\n  Calibration<Chain> c{};\n" << body << "  return c;\n}\n\n"
    << "}  // namespace " << name_space << "\n";
  out.text = h.str();
  return out;
}

}  // namespace

CalibrationHeader ehb_calibration_header(const sim::EhbScenarioOptions& options) {
  const auto chain = sim::make_ehb_controller<float>(options);
  const auto& p = chain.params();
  Assignments a;
  a.e("c.params.controller", p.controller, "ehctl::control::EhbControllerType");
  a.b("c.params.friction_compensation", p.friction_compensation);
  a.f("c.params.sample_time", p.sample_time);
  a.f("c.params.radians_per_count", p.radians_per_count);
  a.f("c.params.pedal_arm_radius", p.pedal_arm_radius);
  ehb_smc(a, "c.params.smc", p.smc);
  ehb_smc(a, "c.params.pedal_smc", p.pedal_smc);
  pid(a, "c.params.pid", p.pid);
  a.f("c.params.fuzzy.error_scale", p.fuzzy.error_scale);
  a.f("c.params.fuzzy.error_rate_scale", p.fuzzy.error_rate_scale);
  a.f("c.params.fuzzy.friction_scale", p.fuzzy.friction_scale);
  a.f("c.params.fuzzy.output_scale", p.fuzzy.output_scale);
  a.e("c.params.fuzzy.conjunction", p.fuzzy.conjunction, "ehctl::control::fuzzy::TNorm");
  a.f("c.params.load_torque_per_pa", p.load_torque_per_pa);
  a.f("c.params.map.pedal_ratio", p.map.pedal_ratio);
  a.f("c.params.map.idle_stroke", p.map.idle_stroke);
  a.f("c.params.map.a", p.map.a);
  a.f("c.params.map.b", p.map.b);
  a.f("c.params.map.p_max", p.map.p_max);
  const auto& f = p.pedal_filter;
  a.f("c.params.pedal_filter.sample_time", f.sample_time);
  a.f("c.params.pedal_filter.acceleration_noise_std", f.acceleration_noise_std);
  a.f("c.params.pedal_filter.measurement_noise_std", f.measurement_noise_std);
  a.f("c.params.pedal_filter.initial_stroke", f.initial_stroke);
  a.f("c.params.pedal_filter.initial_velocity", f.initial_velocity);
  a.f("c.params.pedal_filter.initial_stroke_std", f.initial_stroke_std);
  a.f("c.params.pedal_filter.initial_velocity_std", f.initial_velocity_std);
  a.b("c.params.prefill", p.prefill);
  a.f("c.params.speed_filter_time_constant", p.speed_filter_time_constant);
  a.f("c.params.idle_stroke", p.idle_stroke);
  a.f("c.params.prefill_push_rod", p.prefill_push_rod);
  a.f("c.params.home_tolerance", p.home_tolerance);
  // The compensator: paper A's four lines, least-squares fitted in double on the host.
  four_line_branch(a, "c.compensator.positive", chain.compensator().params().positive);
  four_line_branch(a, "c.compensator.negative", chain.compensator().params().negative);
  // The pedal filter's steady gain from the Riccati iteration (double, cast to float).
  a.f("c.pedal_gain[0]", chain.pedal_filter().gain()(0, 0));
  a.f("c.pedal_gain[1]", chain.pedal_filter().gain()(1, 0));
  a.expect_all_fields("c.params", p);
  a.expect_all_fields("c.compensator", chain.compensator().params());
  return header(
      "the EHB pressure controller chain's calibration (float)", "ehctl params ehb --emit-c",
      "ehb_calibration",
      "#include \"ehctl/control/ehb_pressure_controller.hpp\"\n",
      "/// Everything EhbPressureController's calibration constructor takes; `Chain` is an\n"
      "/// EhbPressureController<float, ...> (with or without the fuzzy controller).\n"
      "template <typename Chain = ehctl::control::EhbPressureController<float>>\n"
      "struct Calibration {\n"
      "  typename Chain::Params params;\n"
      "  ehctl::friction::FourLineParams<float> compensator;\n"
      "  float pedal_gain[2];  ///< steady Kalman gain [K_s (-), K_v (1/s)]\n"
      "};\n",
      "template <typename Chain = ehctl::control::EhbPressureController<float>>\n"
      "Calibration<Chain> calibration()", a);
}

CalibrationHeader ehs_calibration_header(const sim::EhsScenarioOptions& options) {
  const auto controller = sim::make_ehs_controller<float>(options);
  const auto& p = controller.params();
  Assignments a;
  a.e("c.params.type", p.type, "ehctl::control::EhsControllerType");
  a.e("c.params.compensation", p.compensation, "ehctl::control::EhsFrictionCompensation");
  a.f("c.params.area", p.area);
  a.f("c.params.velocity_filter", p.velocity_filter);
  a.f("c.params.rate_feedforward", p.rate_feedforward);
  lugre_branch(a, "c.params.compensator.positive", p.compensator.positive);
  lugre_branch(a, "c.params.compensator.negative", p.compensator.negative);
  pid(a, "c.params.pid", p.pid);
  a.f("c.params.fuzzy.error_scale", p.fuzzy.error_scale);
  a.f("c.params.fuzzy.friction_scale", p.fuzzy.friction_scale);
  a.f("c.params.fuzzy.error_rate_scale", p.fuzzy.error_rate_scale);
  a.f("c.params.fuzzy.output_scale", p.fuzzy.output_scale);
  a.f("c.params.fuzzy.derivative_filter", p.fuzzy.derivative_filter);
  a.f("c.params.fuzzy.output_small", p.fuzzy.output_small);
  a.f("c.params.fuzzy.output_medium", p.fuzzy.output_medium);
  a.e("c.params.fuzzy.conjunction", p.fuzzy.conjunction, "ehctl::control::fuzzy::TNorm");
  const auto& s = p.smc;
  a.f("c.params.smc.area", s.area);
  a.f("c.params.smc.chamber_volume", s.chamber_volume);
  a.f("c.params.smc.bulk_modulus", s.bulk_modulus);
  a.f("c.params.smc.orifice_coefficient", s.orifice_coefficient);
  a.f("c.params.smc.leakage", s.leakage);
  a.f("c.params.smc.load_stiffness", s.load_stiffness);
  a.f("c.params.smc.min_pressure_drop", s.min_pressure_drop);
  a.f("c.params.smc.lambda", s.lambda);
  a.f("c.params.smc.reaching_rate", s.reaching_rate);
  a.f("c.params.smc.switching_gain", s.switching_gain);
  a.f("c.params.smc.boundary_layer", s.boundary_layer);
  a.f("c.sample_time", float(sim::kEhsTick));
  a.expect_all_fields("c.params", p);
  // The two fuzzy modules as the engine's fast path precomputes them (the centroid
  // tables in double): the image builds its PartitionEngines from these.
  fuzzy_module(a, "c.friction_module", fuzzy_tables(controller.fuzzy().friction_module(), "friction"));
  fuzzy_module(a, "c.pd_module", fuzzy_tables(controller.fuzzy().pd_module(), "PD"));
  return header("the EHS force controller's calibration (float)", "ehctl params ehs --emit-c",
                "ehs_calibration",
                "#include \"ehctl/control/ehs_force_controller.hpp\"\n",
                "/// Everything EhsForceController's calibration constructor takes; `Chain` is an\n"
                "/// EhsForceController<float, ...> (CompiledEhsForceController: the fuzzy\n"
                "/// modules run from the tables), and the loop's constants.\n"
                "template <typename Chain = ehctl::control::CompiledEhsForceController<float>>\n"
                "struct Calibration {\n"
                "  typename Chain::Params params;\n"
                "  /// The fuzzy modules' tables (module 1 friction, module 2 PD).\n"
                "  ehctl::control::fuzzy::PartitionEngine<float, 7>::Tables friction_module, pd_module;\n"
                "  float sample_time;  ///< dt of each step [s]\n"
                "};\n",
                "template <typename Chain = ehctl::control::CompiledEhsForceController<float>>\n"
                "constexpr Calibration<Chain> calibration()", a);
}

// The images: EHB SMC with compensation, EHS two-module fuzzy with the steady LuGre
// estimate; every gain and model value as --params/--set leave them.
struct EcuImage {
  const char* plant;
  const char* controller;
  const char* friction_comp;
  const char* file;
};
constexpr EcuImage kEcuImages[] = {
    {"ehb", "smc", "on", "ehb_smc.elf"},
    {"ehs", "fuzzy", "steady", "ehs_fuzzy.elf"},
};

const EcuImage* ecu_image_of(const std::string& plant) {
  for (const auto& image : kEcuImages)
    if (plant == image.plant) return &image;
  return nullptr;
}

ScenarioChoice pil_scenario_choice(const std::string& scenario, const std::string& friction_comp) {
  // An unknown scenario gets resolve_scenario_choice's own message.
  const EcuImage* image = ecu_image_of(resolve_scenario_choice(scenario, "", "").plant);
  if (image == nullptr)
    throw InputError("--controller pil: the ECU images run the EHB and EHS chains; " + scenario +
                     " has no image");
  const ScenarioChoice choice = resolve_scenario_choice(scenario, image->controller, friction_comp);
  if (choice.friction_comp != image->friction_comp)
    throw InputError(std::string("--controller pil: the ") + image->file +
                     " image is built with --friction-comp " + image->friction_comp + ", not " +
                     choice.friction_comp);
  return choice;
}

std::string pil_image_file(const ScenarioChoice& choice) {
  const EcuImage* image = ecu_image_of(choice.plant);
  if (image == nullptr)
    throw InputError("--controller pil: plant " + choice.plant + " has no ECU image");
  return image->file;
}

CalibrationHeader ecu_calibration_header(const std::string& set, const ParamOptions& params) {
  if (set == "ehb") {
    const auto choice = pil_scenario_choice("ehb-pedal", "");
    return ehb_calibration_header(ehb_scenario_options(choice, params, 1, sim::Scalar::kFloat));
  }
  if (set == "ehs") {
    const auto choice = pil_scenario_choice("ehs-sine", "");
    auto options = ehs_scenario_options(choice, params, 1, sim::Scalar::kFloat);
    // The compensator `ehctl sim` and controller_node estimate with: identified on the
    // simulated rig (cached), not the parameter set's controller.compensator.
    use_rig_ehs_compensator(options, params, "");
    return ehs_calibration_header(options);
  }
  throw InputError("--emit-c: only the ehb and ehs parameter sets have an ECU image, not '" +
                   set + "'");
}

void write_ecu_calibration(const std::string& set, const ParamOptions& params,
                           const std::string& file) {
  write_text_file(file, ecu_calibration_header(set, params).text);
}

}  // namespace ehctl::cli
