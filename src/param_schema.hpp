#pragma once
/// @file
/// A table of named parameters: the one place that knows every dotted key, its unit
/// and source comment, and how to read and write it. The YAML parameter file, the
/// `--set dotted.key=value` overrides and the `ehctl params` printout all go through
/// it, so they cannot disagree.
///
/// A parameter set (friction today; ehb, ehs later) registers its fields with
/// `add_number` / `add_choice` (pointers into its C++ Params structs), its section
/// comments, and a validator per Params struct that returns the library's `Status`.
/// Keys are dotted paths, e.g. "friction.lugre.positive.f_c"; the sections are the
/// prefixes of the keys.

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "ehctl/core/status.hpp"

namespace YAML {
class Node;
}

namespace ehctl::cli {

/// Validation of an integer parameter held in a double (the schema stores numbers as
/// double): finite, whole and within [lo, hi]; otherwise kOutOfRange on `field`.
Status check_whole_number(double value, double lo, double hi, const char* field);

class ParamSchema {
 public:
  struct Field {
    std::string key;                                     ///< full dotted key
    std::string comment;                                 ///< "<what> [<unit>], <source>"
    double* number = nullptr;                            ///< numeric field, or
    std::vector<std::string> choices;                    ///< a choice field's values
    std::function<std::string()> get_choice;             ///< current choice
    std::function<void(const std::string&)> set_choice;  ///< set one of `choices`
    bool is_choice() const { return number == nullptr; }
  };

  ParamSchema() = default;
  ParamSchema(const ParamSchema&) = delete;  // holds pointers into the owner's Params
  ParamSchema& operator=(const ParamSchema&) = delete;

  void add_number(const std::string& key, double& value, const std::string& comment);
  void add_choice(const std::string& key, std::vector<std::string> choices,
                  std::function<std::string()> get, std::function<void(const std::string&)> set,
                  const std::string& comment);
  /// Comment printed on a section's line, e.g. ("friction.lugre", "also lugre-steady").
  void add_section_comment(const std::string& section, const std::string& comment);
  /// `check()` validates one Params struct whose Status fields are relative to
  /// `prefix`: Status field "positive.f_s" with prefix "friction.lugre" names
  /// "friction.lugre.positive.f_s".
  void add_validator(const std::string& prefix, std::function<Status()> check);

  const std::vector<Field>& fields() const { return fields_; }
  const Field* find(const std::string& key) const;
  /// True when `key` is a section (a proper prefix of some field key).
  bool is_section(const std::string& key) const;
  /// Names directly below `section` ("" = the top level), in registration order.
  std::vector<std::string> children(const std::string& section) const;

  /// Load a YAML parameter file over the current values. Any subset of keys may be
  /// given; an unknown key, a value of the wrong kind or a bad shape throws
  /// InputError "file:line:column: dotted.key: reason".
  void load_yaml_file(const std::string& path);
  /// Load YAML text (as load_yaml_file; `name` is used in messages).
  void load_yaml_text(const std::string& text, const std::string& name);
  /// Apply one "dotted.key=value" override; throws InputError when malformed/unknown.
  void apply_set(const std::string& assignment);
  /// Run every validator; throws InputError "origin: dotted.key: rule, got value",
  /// where origin is where that value came from (file:line, --set) or the file.
  void validate() const;

  /// Text of the YAML block-style file for the fields under `section` (a top-level
  /// name like "friction" or a deeper one like "friction.lugre"; the enclosing
  /// sections are printed too). `header` lines are printed first as comments;
  /// `comment_for`, if given, replaces a field's comment.
  std::string to_yaml(const std::string& section, const std::vector<std::string>& header,
                      const std::function<std::string(const Field&)>& comment_for = {}) const;

  /// The current value of a field as text (YAML number or choice).
  std::string value_text(const Field& field) const;

 private:
  Field* find_mutable(const std::string& key);
  void load_node(const YAML::Node& node, const std::string& section, const std::string& name);
  void set_from_text(Field& field, const std::string& text, const std::string& where);

  std::vector<Field> fields_;
  std::map<std::string, std::string> section_comments_;
  std::vector<std::pair<std::string, std::function<Status()>>> validators_;
  std::map<std::string, std::string> origin_;  ///< key → "file:line" or "--set key=value"
  std::string last_file_;                      ///< the last parameter file loaded
};

}  // namespace ehctl::cli
