#include "fis_parser.hpp"

#include <cctype>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "errors.hpp"
#include "input_limits.hpp"
#include "number_format.hpp"

namespace ehctl::cli {

std::optional<control::fuzzy::TermShape> shape_of(const std::string& matlab_type) {
  using control::fuzzy::TermShape;
  for (int s = 0; s <= static_cast<int>(TermShape::kPi); ++s) {
    const auto shape = static_cast<TermShape>(s);
    if (matlab_type == control::fuzzy::matlab_name(shape)) return shape;
  }
  return std::nullopt;
}

std::string supported_shapes() {
  std::string list;
  for (int s = 0; s <= static_cast<int>(control::fuzzy::TermShape::kPi); ++s)
    list += (list.empty() ? "" : ", ") +
            std::string(control::fuzzy::matlab_name(static_cast<control::fuzzy::TermShape>(s)));
  return list;
}

namespace {

struct Entry {
  std::string value;
  std::size_t line = 0;
};

struct Section {
  std::string name;
  std::size_t line = 0;
  std::map<std::string, Entry> entries;
  std::vector<std::pair<std::string, std::size_t>> rule_lines;  // [Rules] only
};

class Parser {
 public:
  explicit Parser(std::string path) : path_(std::move(path)) {}

  [[noreturn]] void fail(std::size_t line, const std::string& message) const {
    throw InputError(path_ + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " +
                     message);
  }

  FisSystem parse(std::istream& in) {
    read_sections(in);
    FisSystem system;
    system.path = path_;
    const Section& sys = section("System", 0);
    check_keys(sys, {"Name", "Type", "Version", "NumInputs", "NumOutputs", "NumRules", "AndMethod",
                     "OrMethod", "ImpMethod", "AggMethod", "DefuzzMethod"});
    system.name = optional_string(sys, "Name", "");
    system.type = expect_method(sys, "Type", {"mamdani", "sugeno"},
                                "MATLAB's standard systems are Mamdani and Sugeno");
    sugeno_ = system.type == "sugeno";
    system.and_method = expect_method(sys, "AndMethod", {"min", "prod"}, "");
    system.or_method = expect_method(sys, "OrMethod", {"max", "probor"}, "");
    system.imp_method = expect_method(sys, "ImpMethod", {"min", "prod"}, "");
    system.agg_method = expect_method(sys, "AggMethod", {"max", "sum", "probor"}, "");
    system.defuzz_method =
        sugeno_ ? expect_method(sys, "DefuzzMethod", {"wtaver", "wtsum"}, "for a Sugeno system")
                : expect_method(sys, "DefuzzMethod", {"centroid", "bisector", "mom", "som", "lom"},
                                "for a Mamdani system");
    const int num_inputs = count(sys, "NumInputs", 1, kMaxVariables);
    const int num_outputs = count(sys, "NumOutputs", 1, kMaxVariables);
    const int num_rules = count(sys, "NumRules", 0, kMaxRuleLines);
    num_inputs_ = num_inputs;

    for (int i = 1; i <= num_inputs; ++i)
      system.inputs.push_back(
          variable("Input" + std::to_string(i), sys.entries.at("NumInputs"), false));
    for (int j = 1; j <= num_outputs; ++j)
      system.outputs.push_back(
          variable("Output" + std::to_string(j), sys.entries.at("NumOutputs"), true));
    for (const auto& [name, s] : sections_) {
      if (name == "System" || name == "Rules") continue;
      // InputN/OutputN beyond the declared counts.
      bool known = false;
      for (int i = 1; i <= num_inputs; ++i) known = known || name == "Input" + std::to_string(i);
      for (int j = 1; j <= num_outputs; ++j) known = known || name == "Output" + std::to_string(j);
      if (!known) {
        fail(s.line, "unexpected section [" + name + "] (NumInputs=" + std::to_string(num_inputs) +
                         ", NumOutputs=" + std::to_string(num_outputs) + ")");
      }
    }
    check_unique_names(system);

    const Section& rules = section("Rules", sys.entries.at("NumRules").line);
    for (const auto& [text, line] : rules.rule_lines)
      system.rules.push_back(rule(text, line, system));
    if (static_cast<int>(system.rules.size()) != num_rules) {
      fail(sys.entries.at("NumRules").line, "NumRules=" + std::to_string(num_rules) +
                                                " but [Rules] (line " + std::to_string(rules.line) +
                                                ") has " + std::to_string(system.rules.size()) +
                                                " rule lines");
    }
    return system;
  }

 private:
  static std::string trim_copy(std::string_view s) { return std::string(trim(s)); }

  // Caps that keep the work and memory bounded on any input (a .fis file is a few
  // kilobytes; MATLAB's own examples are under 100 kB). The file's size is capped
  // where it is read (read_fis: read_bounded_text).
  static constexpr std::size_t kMaxLineBytes = 64u << 10;
  static constexpr int kMaxVariables = 1000;
  static constexpr int kMaxMembershipFunctions = 1000;
  static constexpr int kMaxRuleLines = 100000;
  static constexpr std::size_t kMaxNumbers = 1000;

  std::vector<std::string> read_lines(std::istream& in) const {
    std::vector<std::string> lines(1);
    char block[4096];
    while (in) {
      in.read(block, sizeof block);
      const std::size_t n = static_cast<std::size_t>(in.gcount());
      for (std::size_t i = 0; i < n; ++i) {
        if (block[i] == '\n') {
          lines.emplace_back();
        } else {
          if (lines.back().size() >= kMaxLineBytes)
            fail(lines.size(), "line longer than " + std::to_string(kMaxLineBytes) + " bytes");
          if (block[i] == '\0') fail(lines.size(), "NUL byte: not a text file");
          lines.back() += block[i];
        }
      }
    }
    if (lines.back().empty()) lines.pop_back();
    return lines;
  }

  void read_sections(std::istream& in) {
    std::size_t number = 0;
    Section* current = nullptr;
    for (std::string line : read_lines(in)) {
      ++number;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (number == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);
      const std::string text = trim_copy(line);
      if (text.empty() || text[0] == '%' || text[0] == '#') continue;
      if (text.front() == '[') {
        if (text.back() != ']') fail(number, "malformed section header '" + text + "'");
        const std::string name = trim_copy(std::string_view(text).substr(1, text.size() - 2));
        const bool valid = name == "System" || name == "Rules" ||
                           (name.rfind("Input", 0) == 0 && is_index(name.substr(5))) ||
                           (name.rfind("Output", 0) == 0 && is_index(name.substr(6)));
        if (!valid) {
          fail(number,
               "unknown section [" + name + "] (expected [System], [InputN], [OutputN], [Rules])");
        }
        if (sections_.count(name)) {
          fail(number, "duplicate section [" + name + "] (first at line " +
                           std::to_string(sections_[name].line) + ")");
        }
        current = &sections_[name];
        current->name = name;
        current->line = number;
        continue;
      }
      if (current == nullptr) fail(number, "text before the first section: '" + text + "'");
      if (current->name == "Rules") {
        current->rule_lines.emplace_back(text, number);
        continue;
      }
      const std::size_t eq = text.find('=');
      if (eq == std::string::npos) fail(number, "expected Key=value, got '" + text + "'");
      const std::string key = trim_copy(std::string_view(text).substr(0, eq));
      const std::string value = trim_copy(std::string_view(text).substr(eq + 1));
      if (key.empty()) fail(number, "empty key");
      if (current->entries.count(key)) {
        fail(number, "duplicate key '" + key + "' in [" + current->name + "] (first at line " +
                         std::to_string(current->entries[key].line) + ")");
      }
      current->entries[key] = Entry{value, number};
    }
  }

  static bool is_index(const std::string& s) {
    if (s.empty() || s[0] == '0') return false;
    for (char c : s)
      if (!std::isdigit(static_cast<unsigned char>(c))) return false;
    return true;
  }

  const Section& section(const std::string& name, std::size_t reference_line) const {
    const auto it = sections_.find(name);
    if (it == sections_.end()) fail(reference_line, "missing section [" + name + "]");
    return it->second;
  }

  void check_keys(const Section& s, const std::vector<std::string>& allowed) const {
    for (const auto& [key, entry] : s.entries) {
      bool ok = false;
      for (const auto& a : allowed) ok = ok || key == a;
      if (!ok) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(entry.line, "unknown key '" + key + "' in [" + s.name + "] (valid: " + list + ")");
      }
    }
  }

  const Entry& required(const Section& s, const std::string& key) const {
    const auto it = s.entries.find(key);
    if (it == s.entries.end()) fail(s.line, "[" + s.name + "] has no " + key + "=");
    return it->second;
  }

  // 'text' → text
  std::string quoted(const Entry& e, const std::string& key) const {
    const std::string& v = e.value;
    if (v.size() < 2 || v.front() != '\'' || v.back() != '\'')
      fail(e.line, key + ": expected a quoted string like 'name', got " + v);
    return v.substr(1, v.size() - 2);
  }

  std::string optional_string(const Section& s, const std::string& key,
                              const std::string& fallback) const {
    const auto it = s.entries.find(key);
    return it == s.entries.end() ? fallback : quoted(it->second, key);
  }

  std::string expect_method(const Section& s, const std::string& key,
                            const std::vector<std::string>& supported,
                            const std::string& why) const {
    const Entry& e = required(s, key);
    const std::string value = quoted(e, key);
    for (const auto& v : supported)
      if (value == v) return value;
    std::string list;
    for (const auto& v : supported) list += (list.empty() ? "'" : ", '") + v + "'";
    fail(e.line, key + "='" + value + "' is not supported (supported: " + list + ")" +
                     (why.empty() ? "" : "; " + why));
  }

  int integer(const Entry& e, const std::string& key) const {
    double x = 0;
    if (!parse_double(e.value, x) || !std::isfinite(x) || x != std::floor(x) || x < 0 || x > 1e6) {
      fail(e.line, key + ": expected a non-negative whole number, got '" + e.value + "'");
    }
    return static_cast<int>(x);
  }

  int count(const Section& s, const std::string& key, int minimum, int maximum) const {
    const Entry& e = required(s, key);
    const int n = integer(e, key);
    if (n < minimum) fail(e.line, key + " must be >= " + std::to_string(minimum));
    if (n > maximum) fail(e.line, key + " must be <= " + std::to_string(maximum));
    return n;
  }

  // [a b c] or [a,b,c] → numbers
  std::vector<double> vector_of_numbers(const std::string& text, std::size_t line,
                                        const std::string& what) const {
    const std::string t = trim_copy(text);
    if (t.size() < 2 || t.front() != '[' || t.back() != ']')
      fail(line, what + ": expected [numbers], got '" + t + "'");
    std::string body = t.substr(1, t.size() - 2);
    for (char& c : body)
      if (c == ',' || c == ';') c = ' ';
    std::istringstream words(body);
    std::vector<double> out;
    std::string word;
    while (words >> word) {
      double x = 0;
      if (!parse_double(word, x)) fail(line, what + ": '" + word + "' is not a number");
      if (!std::isfinite(x)) fail(line, what + ": '" + word + "' is not finite");
      out.push_back(x);
      if (out.size() > kMaxNumbers)
        fail(line, what + ": more than " + std::to_string(kMaxNumbers) + " numbers");
    }
    return out;
  }

  FisVariable variable(const std::string& name, const Entry& count_entry, bool is_output) {
    const auto it = sections_.find(name);
    if (it == sections_.end()) {
      fail(count_entry.line, "missing section [" + name + "] (declared by " +
                                 (name[0] == 'I' ? "NumInputs=" : "NumOutputs=") +
                                 count_entry.value + ")");
    }
    const Section& s = it->second;
    FisVariable v;
    v.line = s.line;
    const Entry& name_entry = required(s, "Name");
    v.name = quoted(name_entry, "Name");
    if (v.name.empty() || v.name.find(',') != std::string::npos)
      fail(name_entry.line, "Name must be non-empty and contain no comma (it is a CSV column)");
    const Entry& range = required(s, "Range");
    const auto r = vector_of_numbers(range.value, range.line, "Range");
    if (r.size() != 2)
      fail(range.line, "Range: expected [min max], got " + std::to_string(r.size()) + " numbers");
    const bool sugeno_output = is_output && sugeno_;
    if (!(r[0] < r[1]) && !(sugeno_output && r[0] == r[1])) {
      fail(range.line, "Range=[" + format_double(r[0]) + " " + format_double(r[1]) +
                           "] is reversed or empty (need min < max" +
                           (sugeno_output ? ", or min = max for a Sugeno output)" : ")"));
    }
    v.minimum = r[0];
    v.maximum = r[1];
    const Entry& num_entry = required(s, "NumMFs");
    // MATLAB allows an input with no membership functions (no rule can use it).
    const int num_mfs = count(s, "NumMFs", is_output ? 1 : 0, kMaxMembershipFunctions);
    for (const auto& [key, entry] : s.entries) {
      if (key == "Name" || key == "Range" || key == "NumMFs") continue;
      if (key.rfind("MF", 0) != 0 || !is_index(key.substr(2))) {
        fail(entry.line, "unknown key '" + key + "' in [" + name +
                             "] (valid: Name, Range, NumMFs, MF1..MF" + std::to_string(num_mfs) +
                             ")");
      }
      if (key.size() > 8) {
        fail(entry.line, key + ": membership function index too large (NumMFs=" +
                             std::to_string(num_mfs) + ")");
      }
      const int k = std::stoi(key.substr(2));  // at most 6 digits: no overflow
      if (k > num_mfs) {
        fail(entry.line, key + " but NumMFs=" + std::to_string(num_mfs) + " (line " +
                             std::to_string(num_entry.line) + ")");
      }
    }
    for (int k = 1; k <= num_mfs; ++k) {
      const auto mf = s.entries.find("MF" + std::to_string(k));
      if (mf == s.entries.end()) {
        fail(num_entry.line, "NumMFs=" + std::to_string(num_mfs) + " but [" + name + "] has no MF" +
                                 std::to_string(k) + "=");
      }
      v.terms.push_back(membership(mf->second, "MF" + std::to_string(k), is_output && sugeno_));
    }
    return v;
  }

  // 'NB':'trimf',[a b c]
  FisMembership membership(const Entry& e, const std::string& key, bool sugeno_output) const {
    FisMembership m;
    m.line = e.line;
    const std::string& v = e.value;
    const std::size_t q1 = v.find('\'');
    const std::size_t q2 = q1 == std::string::npos ? q1 : v.find('\'', q1 + 1);
    const std::size_t colon = q2 == std::string::npos ? q2 : v.find(':', q2 + 1);
    const std::size_t q3 = colon == std::string::npos ? colon : v.find('\'', colon + 1);
    const std::size_t q4 = q3 == std::string::npos ? q3 : v.find('\'', q3 + 1);
    const std::size_t comma = q4 == std::string::npos ? q4 : v.find(',', q4 + 1);
    if (q1 != 0 || comma == std::string::npos || !trim(v.substr(q2 + 1, colon - q2 - 1)).empty() ||
        !trim(v.substr(colon + 1, q3 - colon - 1)).empty()) {
      fail(e.line, key + ": expected 'name':'type',[params], got " + v);
    }
    m.name = v.substr(q1 + 1, q2 - q1 - 1);
    m.type = v.substr(q3 + 1, q4 - q3 - 1);
    const std::string what = key + " '" + m.name + "': ";
    const bool known = sugeno_output ? (m.type == "constant" || m.type == "linear")
                                     : shape_of(m.type).has_value();
    if (!known) {
      fail(e.line, what + (sugeno_output ? "'" + m.type +
                                               "' is not a Sugeno output function (supported: "
                                               "constant, linear)"
                                         : "unknown membership function type '" + m.type +
                                               "' (supported: " + supported_shapes() + ")"));
    }
    m.params = vector_of_numbers(v.substr(comma + 1), e.line, key + " parameters");
    std::size_t expected = 0;
    if (sugeno_output) {
      if (m.type == "constant") {
        expected = 1;
      } else if (m.type == "linear") {
        expected = static_cast<std::size_t>(num_inputs_) + 1;
      } else {
        fail(e.line, what + "'" + m.type +
                         "' is not a Sugeno output function (supported: constant, linear)");
      }
    } else {
      const auto shape = shape_of(m.type);
      if (!shape) {
        fail(e.line, what + "unknown membership function type '" + m.type +
                         "' (supported: " + supported_shapes() + ")");
      }
      expected = control::fuzzy::parameter_count(*shape);
    }
    // MATLAB pads every parameter row of a system to the longest one with zeros.
    while (m.params.size() > expected && m.params.back() == 0) m.params.pop_back();
    if (m.params.size() != expected) {
      fail(e.line, what + m.type + " takes " + std::to_string(expected) + " parameters" +
                       (sugeno_output && m.type == "linear" ? " (one per input, then the constant)" : "") +
                       ", got " + std::to_string(m.params.size()) + " (beyond them only zero padding)");
    }
    if (sugeno_output) return m;
    if (m.type == "trimf" || m.type == "trapmf") {
      for (std::size_t i = 1; i < m.params.size(); ++i) {
        if (m.params[i] < m.params[i - 1])
          fail(e.line, what + "parameters must be non-decreasing");
      }
      if (!(m.params.front() < m.params.back()))
        fail(e.line, what + "zero-width membership function");
    }
    const control::fuzzy::Termd term =
        control::fuzzy::Termd::from_parameters(*shape_of(m.type), m.params.data());
    const Status status = term.validate();
    if (!status) fail(e.line, what + status.rule());
    return m;
  }

  void check_unique_names(const FisSystem& system) const {
    std::map<std::string, std::size_t> seen;
    auto check = [&](const FisVariable& v) {
      const auto [it, inserted] = seen.emplace(v.name, v.line);
      if (!inserted) {
        fail(v.line, "variable name '" + v.name + "' is also used by the section at line " +
                         std::to_string(it->second));
      }
    };
    for (const auto& v : system.inputs) check(v);
    for (const auto& v : system.outputs) check(v);
  }

  // "1 2, 3 (1) : 1"
  FisRule rule(const std::string& text, std::size_t line, const FisSystem& system) const {
    FisRule r;
    r.line = line;
    const std::size_t comma = text.find(',');
    const std::size_t open = text.find('(');
    const std::size_t close = text.find(')');
    const std::size_t colon = text.find(':');
    if (comma == std::string::npos || open == std::string::npos || close == std::string::npos ||
        colon == std::string::npos || !(comma < open && open < close && close < colon)) {
      fail(line,
           "expected a rule like '1 2, 3 (1) : 1' (antecedents, consequents (weight) : "
           "connective), got '" +
               text + "'");
    }
    auto integers = [&](const std::string& part, const char* what) {
      std::istringstream words(part);
      std::vector<int> out;
      std::string word;
      while (words >> word) {
        double x = 0;
        if (!parse_double(word, x) || x != std::floor(x) || std::abs(x) > 1000)
          fail(line, std::string(what) + ": '" + word + "' is not a whole number");
        out.push_back(static_cast<int>(x));
      }
      return out;
    };
    r.antecedents = integers(text.substr(0, comma), "antecedent");
    r.consequents = integers(text.substr(comma + 1, open - comma - 1), "consequent");
    if (r.antecedents.size() != system.inputs.size()) {
      fail(line, "rule has " + std::to_string(r.antecedents.size()) +
                     " antecedents, the system has " + std::to_string(system.inputs.size()) +
                     " inputs");
    }
    if (r.consequents.size() != system.outputs.size()) {
      fail(line, "rule has " + std::to_string(r.consequents.size()) +
                     " consequents, the system has " + std::to_string(system.outputs.size()) +
                     " outputs");
    }
    const std::string weight_text = text.substr(open + 1, close - open - 1);
    if (!parse_double(weight_text, r.weight) || !(r.weight >= 0 && r.weight <= 1))
      fail(line, "rule weight '" + trim_copy(weight_text) + "' must be a number in [0, 1]");
    const auto connective = integers(text.substr(colon + 1), "connective");
    if (connective.size() != 1 || (connective[0] != 1 && connective[0] != 2))
      fail(line, "rule connective must be 1 (AND) or 2 (OR)");
    r.connective = connective[0];
    bool any = false;
    for (std::size_t i = 0; i < r.antecedents.size(); ++i) {
      const int k = r.antecedents[i];
      const int n = static_cast<int>(system.inputs[i].terms.size());
      if (std::abs(k) > n) {
        fail(line, "antecedent " + std::to_string(i + 1) + " = " + std::to_string(k) + ": input '" +
                       system.inputs[i].name + "' has " + std::to_string(n) +
                       " membership functions");
      }
      any = any || k != 0;
    }
    if (!any) fail(line, "rule has no antecedent (all inputs are 0 = don't care)");
    for (std::size_t j = 0; j < r.consequents.size(); ++j) {
      const int k = r.consequents[j];
      const int n = static_cast<int>(system.outputs[j].terms.size());
      if (k < 0) {
        fail(line, "consequent " + std::to_string(j + 1) + " = " + std::to_string(k) +
                       ": negated consequents (NOT) are not supported");
      }
      if (k > n) {
        fail(line, "consequent " + std::to_string(j + 1) + " = " + std::to_string(k) +
                       ": output '" + system.outputs[j].name + "' has " + std::to_string(n) +
                       " membership functions");
      }
    }
    return r;
  }

  std::string path_;
  std::map<std::string, Section> sections_;
  bool sugeno_ = false;
  int num_inputs_ = 0;
};

}  // namespace

FisSystem read_fis(const std::string& path) {
  const std::string shown = path == "-" ? "<stdin>" : path;
  Parser parser(shown);
  std::istringstream text(read_bounded_text(path, InputLimits::kMaxSmallFileBytes, ".fis file"));
  return parser.parse(text);
}

FisEngine::Params make_params(const FisSystem& system) {
  using namespace control::fuzzy;
  auto where = [&](std::size_t line) { return system.path + ":" + std::to_string(line) + ": "; };
  FisEngine::Params params;
  const bool sugeno = system.type == "sugeno";
  auto variable = [&](const FisVariable& v, bool sugeno_output) {
    if (v.terms.size() > FisEngine::kMaxTerms) {
      throw InputError(where(v.line) + "'" + v.name + "' has " + std::to_string(v.terms.size()) +
                       " membership functions; at most " + std::to_string(FisEngine::kMaxTerms) +
                       " are supported");
    }
    FisEngine::VariableType out{v.minimum, v.maximum};
    if (sugeno_output) return out;
    for (const auto& m : v.terms) out.add_term(Termd::from_parameters(*shape_of(m.type), m.params.data()));
    return out;
  };
  if (system.inputs.size() > FisEngine::kMaxInputs ||
      system.outputs.size() > FisEngine::kMaxOutputs) {
    throw InputError(system.path + ": at most " + std::to_string(FisEngine::kMaxInputs) +
                     " inputs and " + std::to_string(FisEngine::kMaxOutputs) +
                     " outputs are supported");
  }
  if (system.rules.size() > FisEngine::kMaxRules) {
    throw InputError(where(system.rules[FisEngine::kMaxRules].line) + "at most " +
                     std::to_string(FisEngine::kMaxRules) + " rules are supported");
  }
  params.type = sugeno ? SystemType::kSugeno : SystemType::kMamdani;
  for (const auto& v : system.inputs) params.add_input(variable(v, false));
  for (std::size_t j = 0; j < system.outputs.size(); ++j) {
    const FisVariable& v = system.outputs[j];
    params.add_output(variable(v, sugeno));
    if (!sugeno) continue;
    for (const auto& m : v.terms) {
      FisEngine::SugenoTermType t;
      t.linear = m.type == "linear";
      t.offset = m.params.back();
      for (std::size_t i = 0; t.linear && i + 1 < m.params.size(); ++i) t.slope[i] = m.params[i];
      params.add_sugeno_term(j, t);
    }
  }
  for (const auto& r : system.rules) {
    FisEngine::RuleType rule = FisEngine::RuleType::make(
        {}, {}, r.weight, r.connective == 2 ? Connective::kOr : Connective::kAnd);
    for (std::size_t i = 0; i < r.antecedents.size(); ++i) {
      const int k = r.antecedents[i];
      rule.antecedent[i] =
          static_cast<std::int8_t>(k == 0 ? FisEngine::RuleType::kAny : std::abs(k) - 1);
      rule.negated[i] = k < 0;
    }
    for (std::size_t j = 0; j < r.consequents.size(); ++j) {
      const int k = r.consequents[j];
      rule.consequent[j] = static_cast<std::int8_t>(k == 0 ? FisEngine::RuleType::kNone : k - 1);
    }
    params.add_rule(rule);
  }
  params.conjunction = system.and_method == "prod" ? TNorm::kProduct : TNorm::kMinimum;
  params.disjunction = system.or_method == "probor" ? SNorm::kProbabilisticSum : SNorm::kMaximum;
  params.implication = system.imp_method == "prod" ? Implication::kProduct : Implication::kMinimum;
  params.aggregation = system.agg_method == "sum"      ? Aggregation::kSum
                       : system.agg_method == "probor" ? Aggregation::kProbabilisticSum
                                                       : Aggregation::kMaximum;
  const std::string& d = system.defuzz_method;
  params.defuzzification = d == "bisector" ? Defuzzification::kBisector
                           : d == "mom"    ? Defuzzification::kMeanOfMaximum
                           : d == "som"    ? Defuzzification::kSmallestOfMaximum
                           : d == "lom"    ? Defuzzification::kLargestOfMaximum
                           : d == "wtaver" ? Defuzzification::kWeightedAverage
                           : d == "wtsum"  ? Defuzzification::kWeightedSum
                                           : Defuzzification::kCentroid;
  return params;
}

std::unique_ptr<FisEngine> make_engine(const FisSystem& system) {
  auto params = std::make_unique<FisEngine::Params>(make_params(system));
  auto engine = std::make_unique<FisEngine>(*params);
  if (!engine->status()) {
    throw InputError(system.path + ": invalid fuzzy system: " + engine->status().field() + " " +
                     engine->status().rule());
  }
  return engine;
}

namespace {
std::string quote_name(const std::string& s) { return "'" + s + "'"; }
std::string numbers(const double* v, std::size_t n) {
  std::string out = "[";
  for (std::size_t i = 0; i < n; ++i) out += (i ? " " : "") + format_double(v[i]);
  return out + "]";
}
}  // namespace

std::string write_fis(const FisEngine::Params& p, const FisNames& names) {
  using namespace control::fuzzy;
  auto name_of = [](const std::vector<std::string>& list, std::size_t i, const std::string& stem) {
    return i < list.size() ? list[i] : stem + std::to_string(i + 1);
  };
  auto term_name = [&](const std::vector<std::vector<std::string>>& list, std::size_t i,
                       std::size_t k) {
    return i < list.size() && k < list[i].size() ? list[i][k] : "mf" + std::to_string(k + 1);
  };
  const bool sugeno = p.type == SystemType::kSugeno;
  const char* defuzz[] = {"centroid", "bisector", "mom", "som", "lom", "wtaver", "wtsum"};
  const char* agg[] = {"max", "sum", "probor"};
  std::string out = "[System]\n";
  out += "Name=" + quote_name(names.system) + "\n";
  out += std::string("Type=") + (sugeno ? "'sugeno'" : "'mamdani'") + "\n";
  out += "Version=2.0\n";
  out += "NumInputs=" + std::to_string(p.input_count) + "\n";
  out += "NumOutputs=" + std::to_string(p.output_count) + "\n";
  out += "NumRules=" + std::to_string(p.rule_count) + "\n";
  out += std::string("AndMethod=") + (p.conjunction == TNorm::kProduct ? "'prod'" : "'min'") + "\n";
  out += std::string("OrMethod=") +
         (p.disjunction == SNorm::kProbabilisticSum ? "'probor'" : "'max'") + "\n";
  out += std::string("ImpMethod=") + (p.implication == Implication::kProduct ? "'prod'" : "'min'") +
         "\n";
  out += std::string("AggMethod='") + agg[static_cast<int>(p.aggregation)] + "'\n";
  out += std::string("DefuzzMethod='") + defuzz[static_cast<int>(p.defuzzification)] + "'\n";
  auto variable = [&](const FisEngine::VariableType& v, const std::string& header,
                      const std::string& name, bool sugeno_output, std::size_t j,
                      const std::vector<std::vector<std::string>>& terms) {
    out += "\n[" + header + "]\nName=" + quote_name(name) + "\n";
    const double range[2] = {v.minimum, v.maximum};
    out += "Range=" + numbers(range, 2) + "\n";
    out += "NumMFs=" + std::to_string(v.term_count) + "\n";
    for (std::size_t k = 0; k < v.term_count; ++k) {
      out += "MF" + std::to_string(k + 1) + "=" + quote_name(term_name(terms, j, k)) + ":";
      if (sugeno_output) {
        const auto& t = p.sugeno_terms[j][k];
        if (t.linear) {
          std::vector<double> c(t.slope.begin(), t.slope.begin() + p.input_count);
          c.push_back(t.offset);
          out += "'linear'," + numbers(c.data(), c.size()) + "\n";
        } else {
          out += "'constant'," + numbers(&t.offset, 1) + "\n";
        }
        continue;
      }
      const Termd& t = v.terms[k];
      double par[4];
      const std::size_t n = parameter_count(t.shape());
      for (std::size_t i = 0; i < n; ++i) par[i] = t.parameter(i);
      out += quote_name(matlab_name(t.shape())) + "," + numbers(par, n) + "\n";
    }
  };
  for (std::size_t i = 0; i < p.input_count; ++i)
    variable(p.inputs[i], "Input" + std::to_string(i + 1), name_of(names.inputs, i, "input"), false,
             i, names.input_terms);
  for (std::size_t j = 0; j < p.output_count; ++j)
    variable(p.outputs[j], "Output" + std::to_string(j + 1), name_of(names.outputs, j, "output"),
             sugeno, j, names.output_terms);
  out += "\n[Rules]\n";
  for (std::size_t r = 0; r < p.rule_count; ++r) {
    const auto& rule = p.rules[r];
    std::string line;
    for (std::size_t i = 0; i < p.input_count; ++i) {
      const int k = rule.antecedent[i];
      const int v = k < 0 ? 0 : (rule.negated[i] ? -(k + 1) : k + 1);
      line += (i ? " " : "") + std::to_string(v);
    }
    line += ",";
    for (std::size_t j = 0; j < p.output_count; ++j) line += " " + std::to_string(rule.consequent[j] + 1);
    line += " (" + format_double(rule.weight) + ") : " +
            (rule.connective == Connective::kOr ? "2" : "1");
    out += line + "\n";
  }
  return out;
}

}  // namespace ehctl::cli
