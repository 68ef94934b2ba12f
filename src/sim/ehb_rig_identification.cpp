#include "sim/ehb_rig_identification.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include <unistd.h>

#include "csv.hpp"
#include "errors.hpp"
#include "ehctl/core/math.hpp"
#include "ehctl/identification/four_line_fit.hpp"
#include "input_limits.hpp"
#include "sim/seed_statistics.hpp"

namespace ehctl::sim {
namespace {

constexpr double kSpeedStep = 0.005;  // [m/s]: paper A §5.2's 5 mm/s resolution
constexpr double kRamp = 0.02;        // [s]: speed reference ramp from rest
constexpr double kSettleMin = 0.06;   // [s]: PI double pole at 100 rad/s: e^-6 after 60 ms
constexpr double kSettleTravel = 1e-3;  // [m]: and at least this much travel
constexpr double kStartMargin = 0.5e-3;  // [m]: negative runs start this far from the end
constexpr double kSpeedWindow = 0.01;    // [s]: ±10 ms differences for the end speeds

// Bump when the experiment changes, so that cached results of the old one are not used.
constexpr const char* kEhbExperimentVersion = "ehb-rig-v4";  // v4: the plant's sub-steps

struct RunFigures {
  double v = 0, f = 0;   // mean piston speed [m/s], friction torque [N·m]
  double simulated = 0;  // [s]
};

// One constant-speed run of the PI loop (paper A Fig. 11) on the vented rig. The loop
// is in position form: u = B·ω_r + c_p·p + kp·(ω_r − ω̂) + ki·(θ_r − θ), with the
// double pole at `loop_bandwidth` on the nominal inertia (kp = 2·ω_b·J, ki = ω_b²·J).
RunFigures constant_speed_run(const EhbSimPlant& plant, const EhbScenarioOptions& o,
                              double v_ref, std::uint64_t seed) {
  const auto& rig = plant.params();
  plant::EhbSensors<double> sensors(o.sensors, seed);
  const double k = rig.stroke_per_rad();
  const double rad_per_count = o.sensors.radians_per_count();
  const double c_p = rig.load_torque(1.0);
  const double wb = o.identification.loop_bandwidth;
  const double kp = 2 * wb * rig.inertia, ki = wb * wb * rig.inertia;
  const double speed = std::abs(v_ref);
  const double settle = std::max(kSettleMin, kSettleTravel / speed);
  const double window = o.identification.window_travel / speed;
  const double t0 = kRamp + settle, t1 = t0 + window;
  const auto ticks = static_cast<std::size_t>(std::ceil(t1 / kEhbTick)) + 1;

  auto s = plant.initial_state();
  s.theta = v_ref > 0 ? 0.0 : (rig.max_stroke - kStartMargin) / k;
  s.piston_stroke = s.theta * k;
  const double omega_ref = v_ref / k;
  const double filter = 2e-3;  // [s]: encoder speed filter, as the controller's
  std::vector<double> theta(ticks), torque(ticks), pressure(ticks);
  double omega_hat = 0, theta_ref = 0;
  for (std::size_t i = 0; i < ticks; ++i) {
    const double t = double(i) * kEhbTick;
    const auto m = sensors.sample(s, 0.0, rig.circuit_count);
    theta[i] = double(m.encoder_counts) * rad_per_count;
    if (i == 0) theta_ref = theta[0];
    const double diff = i == 0 ? 0.0 : (theta[i] - theta[i - 1]) / kEhbTick;
    omega_hat += kEhbTick / (filter + kEhbTick) * (diff - omega_hat);
    const double omega_r = omega_ref * std::min(t / kRamp, 1.0);
    theta_ref += omega_r * kEhbTick;
    const double u = clamp(rig.motor_damping * omega_r + c_p * m.master_pressure +
                               kp * (omega_r - omega_hat) + ki * (theta_ref - theta[i]),
                           -rig.torque_limit, rig.torque_limit);
    torque[i] = u;
    pressure[i] = m.master_pressure;
    plant::EhbInput<double> in;
    in.motor_torque = u;
    plant.step(s, in, kEhbTick);
  }
  // Window [t0, t1]: the torque u_i acts over [t_i, t_i+1), so its samples i0 .. i1−1
  // belong to the angle change θ(i1) − θ(i0).
  const auto i0 = static_cast<std::size_t>(std::llround(t0 / kEhbTick));
  const auto i1 = std::min(ticks - 1, static_cast<std::size_t>(std::llround(t1 / kEhbTick)));
  const auto w = static_cast<std::size_t>(std::llround(kSpeedWindow / kEhbTick));
  const double duration = double(i1 - i0) * kEhbTick;
  double u_sum = 0, p_sum = 0;
  for (std::size_t i = i0; i < i1; ++i) {
    u_sum += torque[i];
    p_sum += pressure[i];
  }
  const double n = double(i1 - i0);
  const double omega_mean = (theta[i1] - theta[i0]) / duration;
  auto omega_at = [&](std::size_t i) {
    const std::size_t a = i >= w ? i - w : 0, b = std::min(ticks - 1, i + w);
    return (theta[b] - theta[a]) / (double(b - a) * kEhbTick);
  };
  const double accel = (omega_at(i1) - omega_at(i0)) / duration;
  RunFigures r;
  r.v = omega_mean * k;
  r.f = u_sum / n - rig.inertia * accel - rig.motor_damping * omega_mean - c_p * p_sum / n;
  r.simulated = double(ticks) * kEhbTick;
  return r;
}

// Appends "name=value;" for every field of a field list (enums as their index).
struct KeyText {
  std::string* out;
  template <class X>
  void operator()(const FieldInfo& info, X& value) {
    char text[64];
    if constexpr (std::is_enum_v<X>)
      std::snprintf(text, sizeof text, "%d", static_cast<int>(value));
    else if constexpr (std::is_floating_point_v<X>)
      std::snprintf(text, sizeof text, "%.17g", double(value));
    else
      std::snprintf(text, sizeof text, "%lld", static_cast<long long>(value));
    *out += std::string(info.name) + "=" + text + ";";
  }
  template <class Sub>
  void section(const char* name, const char*, Sub& sub, const char* const* = nullptr) {
    *out += std::string(name) + "{";
    std::remove_const_t<Sub>::visit_fields(sub, *this);
    *out += "}";
  }
};

template <class P>
void append_fields(std::string& out, const char* name, const P& params) {
  KeyText visitor{&out};
  visitor.section(name, "", params);
}

std::uint64_t fnv1a(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::mutex cache_mutex;
std::map<std::string, std::pair<friction::FourLine<double>::Params, std::string>> cache_memory;

}  // namespace

EhbRigIdentificationResult run_ehb_rig_identification(const EhbScenarioOptions& o) {
  if (const Status s = o.identification.validate(); !s)
    throw cli::InputError("identification." + std::string(s.field()) + ": " + s.rule());
  EhbScenarioOptions rig = o;
  // plant.friction.scale is the mismatch study's drift of the plant after the rig was
  // identified (the compensator "stays nominal"): the rig runs at scale 1.
  rig.friction_scale = 1.0;
  // Vented: the compensation port stays open over the whole stroke (no pressure).
  rig.plant.idle_stroke = rig.plant.max_stroke * (1 - 1e-9);
  // The plant's own integration: vented, the circuit still has stiff states (the nut
  // contact, h·ω = 7.1 at 5 RK4 sub-steps; the vented low chamber), which fewer
  // sub-steps integrate wrongly without diverging (docs/integration.md).
  const EhbSimPlant plant = make_ehb_plant(rig);

  struct Run {
    double v_ref;
    int speed_index;
  };
  std::vector<Run> runs;
  const int n = static_cast<int>(std::lround(o.identification.v_max / kSpeedStep));
  std::vector<int> speed_indices;
  for (double sign : {-1.0, 1.0}) {
    for (int i = 1; i <= n; ++i) {
      const int index = static_cast<int>(speed_indices.size());
      speed_indices.push_back(index);
      for (int rep = 0; rep < o.identification.repetitions; ++rep)
        runs.push_back({sign * kSpeedStep * i, index});
    }
  }
  // Every run has its own sensor-noise seed, derived from the rig's seed.
  const SeedRange all{0, runs.size() - 1};
  const auto figures = run_seeds<RunFigures>(all, [&](std::uint64_t i) {
    return constant_speed_run(plant, rig, runs[i].v_ref, o.identification.seed * 1000003u + i);
  });

  EhbRigIdentificationResult r;
  std::vector<double> v_sum(speed_indices.size(), 0.0), f_sum(speed_indices.size(), 0.0);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    v_sum[runs[i].speed_index] += figures[i].v;
    f_sum[runs[i].speed_index] += figures[i].f;
    r.simulated_s += figures[i].simulated;
  }
  r.runs = static_cast<int>(runs.size());
  for (std::size_t j = 0; j < speed_indices.size(); ++j) {
    r.v.push_back(v_sum[j] / o.identification.repetitions);
    r.f.push_back(f_sum[j] / o.identification.repetitions);
  }
  const auto fit = identification::fit_four_line(r.v.data(), r.f.data(), r.v.size());
  if (!fit.status)
    throw cli::RunError("identify rig ehb: four-line fit failed: " + std::string(fit.status.field()) +
                        ": " + fit.status.rule());
  if (const Status s = fit.params.validate(); !s)
    throw cli::RunError("identify rig ehb: the fitted four lines are not physical: " +
                        std::string(s.field()) + ": " + s.rule());
  r.four_line = fit.params;
  r.rms_positive = fit.rms_residual_positive;
  r.rms_negative = fit.rms_residual_negative;
  return r;
}

std::string ehb_identification_key(const EhbScenarioOptions& o) {
  std::string text = kEhbExperimentVersion;
  text += ";seed=" + std::to_string(o.identification.seed) + ";";
  append_fields(text, "plant", o.plant);
  text += "model=" + std::to_string(static_cast<int>(o.friction_model)) + ";";
  // Only the family the plant runs: the other one's keys do not change the rig.
  if (o.friction_model == EhbFrictionModel::kTustin)
    append_fields(text, "tustin", o.plant_friction);
  else
    append_fields(text, "loaded_lugre", o.actuator_friction);
  append_fields(text, "sensors", o.sensors);
  append_fields(text, "identification", o.identification);
  char hex[32];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(fnv1a(text)));
  return hex;
}

std::string ehb_cache_dir() {
  if (const char* d = std::getenv("EHCTL_CACHE_DIR"); d && *d) return d;
  if (const char* d = std::getenv("XDG_CACHE_HOME"); d && *d) return std::string(d) + "/ehctl";
  if (const char* d = std::getenv("HOME"); d && *d) return std::string(d) + "/.cache/ehctl";
  return {};
}

namespace {

// The cache file: one "section.name: value" line per four-line field (%.17g reads back
// to the same double), after a comment line naming the key. Written and read only
// here; anything else in the file (an older format, a cut write) is not a hit.
struct CacheLines {
  std::string* out;
  std::string prefix;
  template <class X>
  void operator()(const FieldInfo& info, X& value) {
    char text[40];
    std::snprintf(text, sizeof text, "%.17g", double(value));
    *out += prefix + info.name + ": " + text + "\n";
  }
  template <class Sub>
  void section(const char* name, const char*, Sub& sub, const char* const* = nullptr) {
    CacheLines inner{out, prefix + name + "."};
    std::remove_const_t<Sub>::visit_fields(sub, inner);
  }
};

// Assigns `values` to the fields in the order CacheLines wrote them.
struct CacheValues {
  const std::vector<double>* values;
  std::size_t next = 0;
  template <class X>
  void operator()(const FieldInfo&, X& value) {
    value = X((*values)[next++]);
  }
  template <class Sub>
  void section(const char*, const char*, Sub& sub, const char* const* = nullptr) {
    std::remove_const_t<Sub>::visit_fields(sub, *this);
  }
};

std::string cache_text(const std::string& key, friction::FourLine<double>::Params p) {
  std::string text = "# ehctl rig identification cache, key " + key + "\n";
  CacheLines lines{&text, ""};
  friction::FourLine<double>::Params::visit_fields(p, lines);
  return text;
}

bool read_cache(const std::string& file, const std::string& key,
                friction::FourLine<double>::Params& p) {
  std::string content;
  try {
    content = cli::read_bounded_text(file, cli::InputLimits::kMaxSmallFileBytes, "cache file");
  } catch (const cli::InputError&) {
    return false;
  }
  const auto want = cache_text(key, p);  // the same lines, values aside
  std::istringstream got(content), expected(want);
  std::string g, e;
  std::vector<double> values;
  while (std::getline(expected, e)) {
    if (!std::getline(got, g)) return false;
    const auto colon = e.find(": ");
    if (colon == std::string::npos) {
      if (g != e) return false;  // the comment line: another key
      continue;
    }
    if (g.compare(0, colon + 2, e, 0, colon + 2) != 0) return false;
    char* end = nullptr;
    const double v = std::strtod(g.c_str() + colon + 2, &end);
    if (end == g.c_str() + colon + 2 || *end != '\0' || !std::isfinite(v)) return false;
    values.push_back(v);
  }
  if (std::getline(got, g)) return false;
  CacheValues read{&values};
  friction::FourLine<double>::Params::visit_fields(p, read);
  return static_cast<bool>(p.validate());
}

const std::pair<friction::FourLine<double>::Params, std::string>& cached_identification(
    const EhbScenarioOptions& o) {
  const std::string key = ehb_identification_key(o);
  std::lock_guard<std::mutex> lock(cache_mutex);
  if (auto it = cache_memory.find(key); it != cache_memory.end()) return it->second;
  const std::string dir = ehb_cache_dir();
  const std::string file = dir.empty() ? "" : dir + "/ehb-compensator-" + key + ".yaml";
  // A damaged or older cache file is identified again and overwritten.
  if (friction::FourLine<double>::Params p; !file.empty() && std::filesystem::exists(file) &&
                                            read_cache(file, key, p))
    return cache_memory[key] = {p, "identified on the rig (cached: " + file + ")"};
  const auto r = run_ehb_rig_identification(o);
  std::string source = "identified on the rig (not cached: no cache folder)";
  if (!file.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    // Per process (std::rand() is unseeded: the same name in every process), so that
    // concurrent runs (a campaign's pool, parallel tests) never write one temporary file.
    const std::string tmp = file + ".tmp" + std::to_string(static_cast<long long>(::getpid()));
    {
      std::ofstream out(tmp);
      out << cache_text(key, r.four_line);
    }
    std::filesystem::rename(tmp, file, ec);
    source = ec ? "identified on the rig (cache not writable: " + file + ")"
                : "identified on the rig (cached: " + file + ")";
    if (ec) std::filesystem::remove(tmp, ec);
  }
  return cache_memory[key] = {r.four_line, source};
}
}  // namespace

friction::FourLine<double>::Params ehb_compensator(const EhbScenarioOptions& o) {
  if (o.compensator) return *o.compensator;
  return cached_identification(o).first;
}

std::string ehb_compensator_source(const EhbScenarioOptions& o) {
  if (o.compensator) return o.compensator_source.empty() ? "given" : o.compensator_source;
  return cached_identification(o).second;
}

}  // namespace ehctl::sim
