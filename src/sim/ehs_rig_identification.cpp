#include "sim/ehs_rig_identification.hpp"
#include "sim/ehb_rig_identification.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <type_traits>
#include <unistd.h>

#include "errors.hpp"

namespace ehctl::sim {
namespace {

// Bump when the experiments or their fits change what they return for the same
// parameters: old cache entries are then never read.
constexpr const char* kEhsExperimentVersion = "ehs-rig-2";

// FNV-1a over the field names and values of a field list.
struct HashVisitor {
  std::uint64_t h = 1469598103934665603ull;
  void bytes(const void* p, std::size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ c[i]) * 1099511628211ull;
  }
  void text(const char* s) { bytes(s, std::strlen(s) + 1); }
  template <class X>
  void operator()(const FieldInfo& info, const X& value) {
    text(info.name);
    if constexpr (std::is_floating_point_v<X>) {
      const double d = double(value);
      bytes(&d, sizeof d);
    } else {
      const long long i = static_cast<long long>(value);
      bytes(&i, sizeof i);
    }
  }
  template <class Sub>
  void section(const char* name, const char*, const Sub& sub, const char* const* = nullptr) {
    text(name);
    std::remove_const_t<Sub>::visit_fields(sub, *this);
  }
};

// One cache folder for both rigs (ehb_rig_identification.hpp).
std::filesystem::path cache_dir() { return ehb_cache_dir(); }

constexpr int kValues = 12;

void to_array(const friction::LugreParams<double>& p, double* out) {
  int i = 0;
  for (const auto* b : {&p.positive, &p.negative})
    for (double x : {b->f_c, b->f_s, b->v_s, b->sigma0, b->sigma1, b->sigma2}) out[i++] = x;
}

friction::LugreParams<double> from_array(const double* in) {
  friction::LugreParams<double> p;
  int i = 0;
  for (auto* b : {&p.positive, &p.negative})
    for (double* x : {&b->f_c, &b->f_s, &b->v_s, &b->sigma0, &b->sigma1, &b->sigma2})
      *x = in[i++];
  return p;
}

}  // namespace

std::string ehs_rig_key(const EhsIdentificationOptions& o) {
  HashVisitor v;
  v.text(kEhsExperimentVersion);
  visit_fields(o.plant, v);
  v.section("seal", "", o.plant.seal_friction);
  v.section("truth", "", o.plant_friction);
  v.bytes(&o.friction_scale, sizeof o.friction_scale);
  visit_fields(o.sensors, v);
  visit_fields(o, v);
  const std::uint64_t seed = o.seed;
  v.bytes(&seed, sizeof seed);
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(v.h));
  return hex;
}

EhsRigCompensator identify_ehs_rig(EhsIdentificationOptions o) {
  o.diagnostics = false;
  o.four_line = false;
  const EhsIdentificationResult r = run_ehs_identification(o);
  if (!r.lugre_steady_ok)
    throw cli::RunError("identify rig ehs: steady-state fit failed: " + r.lugre_steady_error);
  if (!r.lugre_dynamic_ok)
    throw cli::RunError("identify rig ehs: dynamic fit failed: " + r.lugre_dynamic_error);
  EhsRigCompensator c;
  c.lugre = r.lugre_steady;
  for (auto [out, in] : {std::pair{&c.lugre.positive, &r.lugre_dynamic.positive},
                         std::pair{&c.lugre.negative, &r.lugre_dynamic.negative}}) {
    out->sigma0 = in->sigma0;
    out->sigma1 = in->sigma1;
  }
  if (const Status s = c.lugre.validate(); !s)
    throw cli::RunError(std::string("identify rig ehs: the identified compensator is not "
                                    "physical: ") + s.field() + ": " + s.rule());
  c.steady_runs = r.steady_v.size();
  c.steady_damped = std::size_t(std::count(r.steady_damped.begin(), r.steady_damped.end(), 1));
  c.steady_left_out = std::size_t(std::count(r.steady_used.begin(), r.steady_used.end(), 0));
  c.dynamic_rms_positive = r.dynamic_rms_positive;
  c.dynamic_rms_negative = r.dynamic_rms_negative;
  c.ripple_floor = r.ripple_floor;
  c.source = "identified";
  return c;
}

EhsRigCompensator cached_ehs_rig_compensator(const EhsIdentificationOptions& o) {
  const std::filesystem::path dir = cache_dir();
  const std::string key = ehs_rig_key(o);
  const std::filesystem::path file = dir.empty() ? dir : dir / ("ehs-rig-" + key + ".txt");
  if (!file.empty()) {
    std::ifstream in(file);
    std::string tag;
    double values[kValues];
    EhsRigCompensator c;
    bool ok = bool(in >> tag) && tag == key;
    for (int i = 0; ok && i < kValues; ++i) ok = bool(in >> values[i]);
    ok = ok && bool(in >> c.steady_runs >> c.steady_damped >> c.steady_left_out >>
                    c.dynamic_rms_positive >> c.dynamic_rms_negative >> c.ripple_floor);
    if (ok) {
      c.lugre = from_array(values);
      ok = bool(c.lugre.validate());
    }
    if (ok) {
      c.source = "cache " + file.string();
      return c;
    }
  }
  EhsRigCompensator c = identify_ehs_rig(o);
  if (!file.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    const std::filesystem::path tmp =
        file.string() + ".tmp" + std::to_string(static_cast<long long>(::getpid()));
    {
      std::ofstream out(tmp);
      double values[kValues];
      to_array(c.lugre, values);
      out.precision(17);
      out << key << "\n";
      for (double x : values) out << x << "\n";
      out << c.steady_runs << " " << c.steady_damped << " " << c.steady_left_out << " "
          << c.dynamic_rms_positive << " " << c.dynamic_rms_negative << " " << c.ripple_floor
          << "\n";
    }
    std::filesystem::rename(tmp, file, ec);  // a cache that cannot be written is no error
    if (ec) std::filesystem::remove(tmp, ec);
  }
  return c;
}

}  // namespace ehctl::sim
