#include "param_schema.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>

#include "errors.hpp"
#include "number_format.hpp"

namespace ehctl::cli {
namespace {

std::vector<std::string> split_key(const std::string& key) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = key.find('.', start);
    parts.push_back(key.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return parts;
}

bool starts_with(const std::string& text, const std::string& prefix) {
  return text.size() >= prefix.size() && text.compare(0, prefix.size(), prefix) == 0;
}

std::string child_key(const std::string& section, const std::string& name) {
  return section.empty() ? name : section + "." + name;
}

std::string at(const std::string& name, const YAML::Mark& mark) {
  if (mark.is_null()) return name;
  return name + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
}

std::string at_line(const std::string& name, const YAML::Mark& mark) {
  if (mark.is_null()) return name;
  return name + ":" + std::to_string(mark.line + 1);
}

const char* kind_of(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null:
      return "nothing";
    case YAML::NodeType::Scalar:
      return "a single value";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a mapping";
    case YAML::NodeType::Undefined:
      return "nothing";
  }
  return "something else";
}

// Length in characters (UTF-8 code points), for aligning comments.
std::size_t display_width(const std::string& text) {
  return static_cast<std::size_t>(std::count_if(text.begin(), text.end(), [](char c) {
    return (static_cast<unsigned char>(c) & 0xC0) != 0x80;
  }));
}

std::string expected_text(const ParamSchema::Field& field) {
  switch (field.kind) {
    case ParamSchema::Kind::kNumber: return "a number";
    case ParamSchema::Kind::kInteger: return "an integer";
    case ParamSchema::Kind::kBool: return "true or false";
    case ParamSchema::Kind::kChoice: return "one of " + join(field.choices, ", ");
  }
  return "a value";
}

// A whole decimal number in int's range, nothing else ("1e3", "2.0" and "0x10" are not).
bool parse_int(const std::string& text, int& out, bool& out_of_range) {
  const std::string t(trim(text));
  out_of_range = false;
  if (t.empty()) return false;
  std::size_t i = (t[0] == '-' || t[0] == '+') ? 1 : 0;
  if (i == t.size()) return false;
  for (std::size_t j = i; j < t.size(); ++j)
    if (t[j] < '0' || t[j] > '9') return false;
  errno = 0;
  const long long value = std::strtoll(t.c_str(), nullptr, 10);
  if (errno == ERANGE || value < INT_MIN || value > INT_MAX) {
    out_of_range = true;
    return false;
  }
  out = static_cast<int>(value);
  return true;
}

}  // namespace

void throw_unnamed_enum(const std::string& key) {
  throw std::logic_error(key + ": an enum parameter needs enum_names()");
}

std::string field_comment(const FieldInfo& info) {
  std::string text = std::string(info.what) + " [" + info.unit + "]";
  if (*info.source != '\0') text += std::string(", ") + info.source;
  return text;
}

void ParamSchema::add_number(const std::string& key, double& value, const std::string& comment) {
  Field field;
  field.key = key;
  field.comment = comment;
  field.number = &value;
  fields_.push_back(std::move(field));
}

void ParamSchema::add_integer(const std::string& key, int& value, const std::string& comment) {
  Field field;
  field.key = key;
  field.comment = comment;
  field.kind = Kind::kInteger;
  field.integer = &value;
  fields_.push_back(std::move(field));
}

void ParamSchema::add_bool(const std::string& key, bool& value, const std::string& comment) {
  Field field;
  field.key = key;
  field.comment = comment;
  field.kind = Kind::kBool;
  field.boolean = &value;
  fields_.push_back(std::move(field));
}

void ParamSchema::add_choice(const std::string& key, std::vector<std::string> choices,
                             std::function<std::string()> get,
                             std::function<void(const std::string&)> set,
                             const std::string& comment) {
  Field field;
  field.key = key;
  field.comment = comment;
  field.kind = Kind::kChoice;
  field.choices = std::move(choices);
  field.get_choice = std::move(get);
  field.set_choice = std::move(set);
  fields_.push_back(std::move(field));
}

void ParamSchema::add_section_comment(const std::string& section, const std::string& comment) {
  section_comments_[section] = comment;
}

void ParamSchema::add_validator(const std::string& prefix, std::function<Status()> check) {
  validators_.emplace_back(prefix, std::move(check));
}

const ParamSchema::Field* ParamSchema::find(const std::string& key) const {
  for (const auto& field : fields_)
    if (field.key == key) return &field;
  return nullptr;
}

ParamSchema::Field* ParamSchema::find_mutable(const std::string& key) {
  for (auto& field : fields_)
    if (field.key == key) return &field;
  return nullptr;
}

bool ParamSchema::is_section(const std::string& key) const {
  if (key.empty()) return true;
  const std::string prefix = key + ".";
  return std::any_of(fields_.begin(), fields_.end(),
                     [&](const Field& f) { return starts_with(f.key, prefix); });
}

std::vector<std::string> ParamSchema::children(const std::string& section) const {
  const std::string prefix = section.empty() ? "" : section + ".";
  std::vector<std::string> names;
  for (const auto& field : fields_) {
    if (!starts_with(field.key, prefix)) continue;
    const std::string rest = field.key.substr(prefix.size());
    const std::string name = rest.substr(0, rest.find('.'));
    if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
  }
  return names;
}

std::string ParamSchema::value_text(const Field& field) const {
  switch (field.kind) {
    case Kind::kNumber: return format_yaml_number(*field.number);
    case Kind::kInteger: return std::to_string(*field.integer);
    case Kind::kBool: return *field.boolean ? "true" : "false";
    case Kind::kChoice: return field.get_choice();
  }
  return "";
}

void ParamSchema::set_from_text(Field& field, const std::string& text, const std::string& where) {
  if (field.kind == Kind::kInteger) {
    int value = 0;
    bool out_of_range = false;
    if (!parse_int(text, value, out_of_range)) {
      throw InputError(where + ": " + field.key + ": '" + std::string(trim(text)) + "' is " +
                       (out_of_range ? "out of range for an integer" : "not an integer"));
    }
    *field.integer = value;
    return;
  }
  if (field.kind == Kind::kBool) {
    const std::string value(trim(text));
    if (value == "true" || value == "1") {
      *field.boolean = true;
    } else if (value == "false" || value == "0") {
      *field.boolean = false;
    } else {
      throw InputError(where + ": " + field.key + ": '" + value + "' is not true or false");
    }
    return;
  }
  if (field.is_choice()) {
    const std::string value(trim(text));
    if (std::find(field.choices.begin(), field.choices.end(), value) == field.choices.end()) {
      throw InputError(where + ": " + field.key + ": '" + value +
                       "' is not one of: " + join(field.choices, ", "));
    }
    field.set_choice(value);
    return;
  }
  double value = 0;
  if (!parse_double(text, value)) {
    throw InputError(where + ": " + field.key + ": '" + text + "' is not a number");
  }
  *field.number = value;
}

void ParamSchema::load_yaml_file(const std::string& path) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error))
    throw InputError(path + ": is a directory, not a parameter file");
  std::ifstream file(path);
  if (!file) throw InputError(path + ": cannot open parameter file for reading");
  std::ostringstream text;
  text << file.rdbuf();
  if (file.bad()) throw InputError(path + ": read error");
  load_yaml_text(text.str(), path);
}

void ParamSchema::load_yaml_text(const std::string& text, const std::string& name) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(at(name, e.mark) + ": YAML syntax error: " + e.msg);
  }
  try {
    std::map<std::string, std::string> seen;
    load_node(root, "", name, seen);
  } catch (const YAML::Exception& e) {
    throw InputError(at(name, e.mark) + ": " + e.msg);
  }
  last_file_ = name;
}

void ParamSchema::load_node(const YAML::Node& node, const std::string& section,
                            const std::string& name, std::map<std::string, std::string>& seen) {
  if (node.IsNull()) return;  // an empty file or an empty section changes nothing
  if (!node.IsMap()) {
    throw InputError(at(name, node.Mark()) + ": " + (section.empty() ? "<top level>" : section) +
                     ": expected a mapping with keys " + join(children(section), ", ") + ", got " +
                     kind_of(node));
  }
  for (auto it = node.begin(); it != node.end(); ++it) {
    // Copies: the iterator's pair is a temporary proxy, a reference into it dangles.
    const YAML::Node key_node = it->first;
    const YAML::Node value = it->second;
    if (!key_node.IsScalar()) {
      throw InputError(at(name, key_node.Mark()) + ": " +
                       (section.empty() ? "<top level>" : section) + ": keys must be names");
    }
    const std::string key = child_key(section, key_node.Scalar());
    // A key (or section) given twice would silently let the last one win.
    if (const auto first = seen.find(key); first != seen.end()) {
      throw InputError(at(name, key_node.Mark()) + ": " + key + ": given twice (first at " +
                       first->second + ")");
    }
    seen[key] = at_line(name, key_node.Mark());
    if (Field* field = find_mutable(key)) {
      if (!value.IsScalar()) {
        throw InputError(at(name, value.Mark()) + ": " + key + ": expected " +
                         expected_text(*field) + ", got " + kind_of(value));
      }
      set_from_text(*field, value.Scalar(), at(name, value.Mark()));
      origin_[key] = at_line(name, value.Mark());
    } else if (is_section(key)) {
      load_node(value, key, name, seen);
    } else {
      throw InputError(at(name, key_node.Mark()) + ": " + key + ": unknown key '" +
                       key_node.Scalar() + "' (expected one of: " + join(children(section), ", ") +
                       ")");
    }
  }
}

void ParamSchema::apply_set(const std::string& assignment) {
  const std::size_t eq = assignment.find('=');
  if (eq == std::string::npos) {
    throw InputError("--set '" + assignment + "': expected dotted.key=value");
  }
  const std::string key(trim(std::string_view(assignment).substr(0, eq)));
  const std::string value(trim(std::string_view(assignment).substr(eq + 1)));
  const std::string where = "--set " + assignment;
  Field* field = find_mutable(key);
  if (!field) {
    if (!key.empty() && is_section(key)) {
      throw InputError(where + ": " + key +
                       ": is a section, not a value (its keys: " + join(children(key), ", ") + ")");
    }
    // Name the deepest section that exists, and what it holds.
    std::string section;
    for (const auto& part : split_key(key)) {
      const std::string longer = child_key(section, part);
      if (!is_section(longer) || find(longer)) break;
      section = longer;
    }
    throw InputError(where + ": unknown key '" + key + "' (" +
                     (section.empty() ? "top-level sections" : section + " has") + ": " +
                     join(children(section), ", ") + ")");
  }
  set_from_text(*field, value, where);
  origin_[key] = where;
}

void ParamSchema::validate() const {
  for (const auto& [prefix, check] : validators_) {
    const Status status = check();
    if (status) continue;
    const std::string key = child_key(prefix, status.field());
    std::string origin = "parameters";
    if (auto it = origin_.find(key); it != origin_.end()) {
      origin = it->second;
    } else if (!last_file_.empty()) {
      origin = last_file_;
    }
    std::string message = origin + ": " + key + ": " + status.rule();
    if (const Field* field = find(key)) message += ", got " + value_text(*field);
    throw InputError(message);
  }
}

std::string ParamSchema::to_yaml(
    const std::string& section, const std::vector<std::string>& header,
    const std::function<std::string(const Field&)>& comment_for) const {
  struct Line {
    std::string text;
    std::string comment;
  };
  std::vector<Line> lines;
  std::vector<std::string> open;  // the sections printed so far on the current path
  for (const auto& field : fields_) {
    if (!section.empty() && field.key != section && !starts_with(field.key, section + "."))
      continue;
    const std::vector<std::string> parts = split_key(field.key);
    std::size_t common = 0;
    while (common < open.size() && common + 1 < parts.size() && open[common] == parts[common])
      ++common;
    open.resize(common);
    for (std::size_t depth = common; depth + 1 < parts.size(); ++depth) {
      open.push_back(parts[depth]);
      const std::string key = join(open, ".");
      const auto comment = section_comments_.find(key);
      lines.push_back({std::string(2 * depth, ' ') + parts[depth] + ":",
                       comment == section_comments_.end() ? "" : comment->second});
    }
    lines.push_back(
        {std::string(2 * (parts.size() - 1), ' ') + parts.back() + ": " + value_text(field),
         comment_for ? comment_for(field) : field.comment});
  }
  std::size_t width = 0;
  for (const auto& line : lines)
    if (!line.comment.empty()) width = std::max(width, display_width(line.text));
  std::string out;
  for (const auto& text : header) out += text.empty() ? "#\n" : "# " + text + "\n";
  for (const auto& line : lines) {
    out += line.text;
    if (!line.comment.empty()) {
      out += std::string(width - display_width(line.text) + 3, ' ');
      out += "# " + line.comment;
    }
    out += '\n';
  }
  return out;
}

}  // namespace ehctl::cli
