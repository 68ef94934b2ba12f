#pragma once
/// @file
/// All of the tool's parameters, how commands load them (`--params FILE`, then each
/// `--set dotted.key=value`, then validation), and the named sets `ehctl params NAME`
/// prints.
///
/// Adding a parameter set (e.g. the EHB plant): a struct member in `Parameters`, a
/// `register_<name>_parameters(schema, values.<name>)` call in ParameterStore's
/// constructor, and an entry in `parameter_sets()`.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "dcm_params_yaml.hpp"
#include "ehb_params_yaml.hpp"
#include "ehs_params_yaml.hpp"
#include "friction_params_yaml.hpp"
#include "param_schema.hpp"

namespace CLI {
class App;
class Option;
}

namespace ehctl::cli {

struct Parameters {
  FrictionParameters friction{};
  EhbParameters ehb{};
  EhsParameters ehs{};
  DcmParameters dcm{};
};

/// Parameters plus the schema that points into them (hence not copyable or movable).
class ParameterStore {
 public:
  /// The keys of one parameter set ("friction": friction.*; "ehb": plant.*,
  /// sensors.*, controller.*), so that sets may reuse top-level names.
  explicit ParameterStore(const std::string& set = "friction");
  ParameterStore(const ParameterStore&) = delete;
  ParameterStore& operator=(const ParameterStore&) = delete;

  Parameters& values() { return values_; }
  const Parameters& values() const { return values_; }
  ParamSchema& schema() { return schema_; }
  const ParamSchema& schema() const { return schema_; }

 private:
  Parameters values_;
  ParamSchema schema_;
};

/// The `--params` / `--set` options of a command.
struct ParamOptions {
  std::string file;               ///< empty: defaults only
  std::vector<std::string> sets;  ///< "dotted.key=value", applied in order after the file
};

/// Add `--params FILE` and `--set KEY=VALUE` (repeatable) to `command`.
void add_param_options(CLI::App& command, ParamOptions& options);

/// Add `--seed N` (the sensor noise's seed, a whole number >= 0) to `command`.
CLI::Option* add_seed_option(CLI::App& command, std::uint64_t& seed);

/// Defaults, then the file, then the overrides, then every validate(); throws
/// InputError naming the file:line or --set and the dotted key.
std::unique_ptr<ParameterStore> load_parameters(const ParamOptions& options,
                                                const std::string& set = "friction");

/// A named set printed by `ehctl params NAME`.
struct ParameterSetInfo {
  std::string name;                                ///< "friction", "ehb", "ehs", "dcm"
  std::string section;                             ///< key prefix printed ("" = whole store)
  bool available = false;                          ///< false: specified, not implemented yet
  std::string description;                         ///< one line for --help
  std::vector<std::string> (*header)() = nullptr;  ///< comment lines at the top
};

const std::vector<ParameterSetInfo>& parameter_sets();
/// Names of the available sets, "a, b".
std::string available_parameter_sets();

}  // namespace ehctl::cli
