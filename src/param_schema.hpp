#pragma once
/// @file
/// A table of named parameters: the one place that knows every dotted key, its unit
/// and source comment, and how to read and write it. The YAML parameter file, the
/// `--set dotted.key=value` overrides and the `ehctl params` printout all go through
/// it, so they cannot disagree.
///
/// A parameter set registers its Params structs with `register_fields` (their field
/// lists, include/ehctl/core/fields.hpp: every parameter leaf becomes a key with its
/// unit and source as the comment, and every nested struct with a `validate()` a
/// validator), plus any host-only value with `add_number` and the like. Keys are dotted
/// paths, e.g. "friction.lugre.positive.f_c"; the sections are the prefixes of the keys.

#include <functional>
#include <map>
#include <string>
#include <type_traits>
#include <vector>

#include "ehctl/core/fields.hpp"
#include "ehctl/core/status.hpp"

namespace YAML {
class Node;
}

namespace ehctl::cli {

class ParamSchema {
 public:
  enum class Kind { kNumber, kInteger, kBool, kChoice };
  struct Field {
    std::string key;                                     ///< full dotted key
    std::string comment;                                 ///< "<what> [<unit>], <source>"
    Kind kind = Kind::kNumber;
    double* number = nullptr;                            ///< kNumber
    int* integer = nullptr;                              ///< kInteger
    bool* boolean = nullptr;                             ///< kBool
    std::vector<std::string> choices;                    ///< kChoice: the values
    std::function<std::string()> get_choice;             ///< current choice
    std::function<void(const std::string&)> set_choice;  ///< set one of `choices`
    bool is_choice() const { return kind == Kind::kChoice; }
  };

  ParamSchema() = default;
  ParamSchema(const ParamSchema&) = delete;  // holds pointers into the owner's Params
  ParamSchema& operator=(const ParamSchema&) = delete;

  void add_number(const std::string& key, double& value, const std::string& comment);
  /// An integer: read as an integer literal in int's range (the Params' validate()
  /// bounds it physically).
  void add_integer(const std::string& key, int& value, const std::string& comment);
  /// A boolean: true/false (also 1/0 as older files wrote it).
  void add_bool(const std::string& key, bool& value, const std::string& comment);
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
  void load_node(const YAML::Node& node, const std::string& section, const std::string& name,
                 std::map<std::string, std::string>& seen);
  void set_from_text(Field& field, const std::string& text, const std::string& where);

  std::vector<Field> fields_;
  std::map<std::string, std::string> section_comments_;
  std::vector<std::pair<std::string, std::function<Status()>>> validators_;
  std::map<std::string, std::string> origin_;  ///< key → "file:line" or "--set key=value"
  std::string last_file_;                      ///< the last parameter file loaded
};

/// "<what> [<unit>], <source>" of a field list entry.
[[noreturn]] void throw_unnamed_enum(const std::string& key);
std::string field_comment(const FieldInfo& info);

namespace schema_detail {

template <class P, class = void>
struct HasValidate : std::false_type {};
template <class P>
struct HasValidate<P, std::enable_if_t<std::is_same_v<decltype(&P::validate), Status (P::*)() const>>>
    : std::true_type {};

template <class E, class = void>
struct HasEnumNames : std::false_type {};
template <class E>
struct HasEnumNames<E, std::void_t<decltype(enum_names(E{}))>> : std::true_type {};

// Registers every parameter leaf of a field list under `prefix`, and a validator for
// each nested struct with an argument-free validate(), innermost first (so an error is
// named under the section it belongs to).
struct Registrar {
  ParamSchema& schema;
  std::string prefix;
  const char* const* hidden = nullptr;

  std::string key(const char* name) const {
    if (*name == '\0') return prefix;
    return prefix.empty() ? std::string(name) : prefix + "." + name;
  }

  template <class X>
  void operator()(const FieldInfo& info, X& value) {
    if (info.role != FieldRole::kParameter || is_hidden(hidden, info.name)) return;
    const std::string k = key(info.name);
    const std::string comment = field_comment(info);
    if constexpr (std::is_same_v<X, double>) {
      schema.add_number(k, value, comment);
    } else if constexpr (std::is_same_v<X, int>) {
      schema.add_integer(k, value, comment);
    } else if constexpr (std::is_same_v<X, bool>) {
      schema.add_bool(k, value, comment);
    } else if constexpr (std::is_enum_v<X>) {
      if constexpr (HasEnumNames<X>::value) register_choice(k, value, comment);
      else throw_unnamed_enum(k);
    } else {
      static_assert(std::is_same_v<X, double>, "parameter fields are double, int, bool or enums");
    }
  }

  template <class X>
  void register_choice(const std::string& k, X& value, const std::string& comment) {
    {
      const EnumNames names = enum_names(X{});
      std::vector<std::string> choices(names.names, names.names + names.count);
      X* target = &value;
      schema.add_choice(
          k, choices,
          [target, names] {
            const int i = static_cast<int>(*target);
            return std::string(i >= 0 && i < names.count ? names.names[i] : "?");
          },
          [target, choices](const std::string& text) {
            for (std::size_t i = 0; i < choices.size(); ++i)
              if (choices[i] == text) *target = static_cast<X>(i);
          },
          comment);
    }
  }

  template <class Sub>
  void section(const char* name, const char* comment, Sub& sub, const char* const* hide = nullptr) {
    if (hide == kAllHidden) return;
    Registrar child{schema, key(name), hide};
    if (*name != '\0' && *comment != '\0') schema.add_section_comment(child.prefix, comment);
    Sub::visit_fields(sub, child);
    child.add_validator(sub);
  }

  template <class P>
  void add_validator(P& params) {
    if constexpr (HasValidate<P>::value) schema.add_validator(prefix, [&params] { return params.validate(); });
  }
};

}  // namespace schema_detail

/// Register the parameter fields of `params` (a struct with a field list) under
/// `prefix`, and its validators. `params` must outlive `schema`.
template <class P>
void register_fields(ParamSchema& schema, const std::string& prefix, P& params) {
  schema_detail::Registrar registrar{schema, prefix};
  P::visit_fields(params, registrar);
  registrar.add_validator(params);
}

}  // namespace ehctl::cli
