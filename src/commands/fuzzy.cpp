// ehctl fuzzy --fis FILE.fis --inputs IN.csv --out OUT.csv
// ehctl fuzzy (--fis FILE.fis | --builtin NAME) --export-fis OUT.fis
#include <CLI/CLI.hpp>

#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands/commands.hpp"
#include "ehctl/control/fuzzy_friction_controller.hpp"
#include "csv.hpp"
#include "errors.hpp"
#include "fis_parser.hpp"
#include "number_format.hpp"

namespace ehctl::cli {
namespace {

struct FuzzyOptions {
  std::string fis;
  std::string inputs;
  std::string out;
  std::string export_fis;
  std::string builtin;
};

// The friction controller's two 7×7 modules, as the controllers build them (double).
FisEngine::Params builtin_params(const std::string& name, FisNames& names) {
  using Controller = control::FuzzyFrictionControllerd;
  const bool friction = name == "friction-module";
  const auto small = Controller::module_params(
      friction ? control::kFuzzyFrictionRules : control::kFuzzyPdRules, control::fuzzy::TNorm::kMinimum);
  FisEngine::Params p;
  for (std::size_t i = 0; i < small.input_count; ++i) {
    FisEngine::VariableType v{small.inputs[i].minimum, small.inputs[i].maximum};
    for (std::size_t k = 0; k < small.inputs[i].term_count; ++k) v.add_term(small.inputs[i].terms[k]);
    p.add_input(v);
  }
  for (std::size_t j = 0; j < small.output_count; ++j) {
    FisEngine::VariableType v{small.outputs[j].minimum, small.outputs[j].maximum};
    for (std::size_t k = 0; k < small.outputs[j].term_count; ++k) v.add_term(small.outputs[j].terms[k]);
    p.add_output(v);
  }
  for (std::size_t r = 0; r < small.rule_count; ++r) {
    const auto& rule = small.rules[r];
    auto out = FisEngine::RuleType::make({}, {}, rule.weight, rule.connective);
    for (std::size_t i = 0; i < small.input_count; ++i) {
      out.antecedent[i] = rule.antecedent[i];
      out.negated[i] = rule.negated[i];
    }
    for (std::size_t j = 0; j < small.output_count; ++j) out.consequent[j] = rule.consequent[j];
    p.add_rule(out);
  }
  p.conjunction = small.conjunction;
  p.disjunction = small.disjunction;
  p.implication = small.implication;
  const std::vector<std::string> seven = {"NB", "NM", "NS", "ZE", "PS", "PM", "PB"};
  names.system = name;
  names.inputs = friction ? std::vector<std::string>{"error", "friction_estimate"}
                          : std::vector<std::string>{"modified_error", "error_rate"};
  names.outputs = {friction ? "modified_error" : "command"};
  names.input_terms = {seven, seven};
  names.output_terms = {seven};
  return p;
}

FisNames names_of(const FisSystem& system) {
  FisNames names;
  names.system = system.name.empty() ? "system" : system.name;
  for (const auto& v : system.inputs) {
    names.inputs.push_back(v.name);
    names.input_terms.emplace_back();
    for (const auto& m : v.terms) names.input_terms.back().push_back(m.name);
  }
  for (const auto& v : system.outputs) {
    names.outputs.push_back(v.name);
    names.output_terms.emplace_back();
    for (const auto& m : v.terms) names.output_terms.back().push_back(m.name);
  }
  return names;
}

void run_export(const FuzzyOptions& options) {
  if (options.fis.empty() == options.builtin.empty())
    throw InputError("--export-fis needs exactly one of --fis FILE or --builtin NAME");
  if (!options.inputs.empty() || !options.out.empty())
    throw InputError("--export-fis does not evaluate: drop --inputs and --out");
  check_outputs({{"--export-fis", options.export_fis}});
  FisNames names;
  FisEngine::Params params;
  if (!options.builtin.empty()) {
    params = builtin_params(options.builtin, names);
  } else {
    const FisSystem system = read_fis(options.fis);
    params = make_params(system);
    names = names_of(system);
  }
  write_text_file(options.export_fis, write_fis(params, names));
}

void run_fuzzy(const FuzzyOptions& options) {
  if (!options.export_fis.empty()) return run_export(options);
  if (options.fis.empty() || options.inputs.empty() || options.out.empty())
    throw InputError("fuzzy needs --fis, --inputs and --out (or --export-fis)");
  if (!options.builtin.empty()) throw InputError("--builtin is only for --export-fis");
  check_outputs({{"--out", options.out}});
  const FisSystem system = read_fis(options.fis);
  const auto engine = make_engine(system);
  const CsvTable table = CsvTable::read(options.inputs);

  std::vector<std::string> names;
  for (const auto& v : system.inputs) names.push_back(v.name);
  table.require_columns(names);
  for (const auto& v : system.outputs) {
    for (const auto& column : table.header()) {
      if (column == v.name) {
        throw InputError(table.path() + ":1: column '" + v.name +
                         "' has the name of an output of " + system.path +
                         " (the output column would be ambiguous)");
      }
    }
  }
  std::vector<std::vector<double>> columns;
  for (const auto& name : names) columns.push_back(table.numbers(name));

  // OUT: the input table's columns as read (text unchanged), then the outputs.
  std::string text;
  for (std::size_t c = 0; c < table.header().size(); ++c)
    text += (c ? "," : "") + table.header()[c];
  for (const auto& v : system.outputs) text += "," + v.name;
  text += '\n';
  std::vector<std::size_t> defaulted(system.outputs.size(), 0);
  FisEngine::Inputs x{};
  for (std::size_t row = 0; row < table.row_count(); ++row) {
    for (std::size_t i = 0; i < names.size(); ++i) x[i] = columns[i][row];
    const auto result = engine->evaluate(x);
    const auto& cells = table.rows()[row].cells;
    for (std::size_t c = 0; c < cells.size(); ++c) text += (c ? "," : "") + cells[c];
    for (std::size_t j = 0; j < system.outputs.size(); ++j) {
      text += "," + format_double(result.outputs[j]);
      if (result.defaulted & (1u << j)) ++defaulted[j];
    }
    text += '\n';
  }
  for (std::size_t j = 0; j < system.outputs.size(); ++j) {
    if (defaulted[j] > 0) {
      std::cerr << "warning: no rule fired for output '" << system.outputs[j].name << "' in "
                << defaulted[j] << " of " << table.row_count()
                << " rows; those rows hold the middle of its range, as MATLAB's evalfis does\n";
    }
  }
  write_text_file(options.out, text);
}

}  // namespace

void register_fuzzy_command(CLI::App& app) {
  auto options = std::make_shared<FuzzyOptions>();
  CLI::App* command =
      app.add_subcommand("fuzzy", "Evaluate a Mamdani fuzzy system from a MATLAB .fis file");
  command->add_option("--fis", options->fis, "MATLAB .fis file; '-' = standard input")
      ->type_name("FILE.fis");
  command
      ->add_option("--inputs", options->inputs,
                   "input CSV with one column per input, named as in the .fis file; "
                   "'-' = standard input")
      ->type_name("IN.csv");
  command->add_option("--out", options->out, "output CSV; '-' = standard output")
      ->type_name("OUT.csv");
  command
      ->add_option("--export-fis", options->export_fis,
                   "write the system (from --fis, or --builtin) as a MATLAB .fis file; "
                   "'-' = standard output")
      ->type_name("OUT.fis");
  command
      ->add_option("--builtin", options->builtin,
                   "with --export-fis: a system built in C++, the fuzzy friction controller's "
                   "'friction-module' or 'pd-module'")
      ->check(CLI::IsMember({"friction-module", "pd-module"}))
      ->type_name("NAME");
  command->footer(
      "Supported .fis: Type 'mamdani'|'sugeno'; AndMethod 'min'|'prod'; OrMethod\n"
      "'max'|'probor'; ImpMethod 'min'|'prod'; AggMethod 'max'|'sum'|'probor'; DefuzzMethod\n"
      "'centroid'|'bisector'|'mom'|'som'|'lom' (Mamdani), 'wtaver'|'wtsum' (Sugeno); MFs\n"
      "trimf trapmf gaussmf gauss2mf gbellmf sigmf dsigmf psigmf smf zmf pimf linsmf linzmf\n"
      "(zero-padded rows accepted), Sugeno outputs 'constant' [z] and 'linear' [p1..pn r];\n"
      "rules 'i1 i2 ..., o1 ... (weight) : 1|2' (0 = don't care, a negative antecedent =\n"
      "NOT, 1 = AND, 2 = OR). Anything else is an error naming the file and line (exit 2).\n"
      "Evaluation: inputs are clamped to their ranges; piecewise-linear max-aggregated\n"
      "centroids are exact, every other Mamdani output is integrated with a proven error\n"
      "bound of 1e-9 of its range (no 101-point sampling as MATLAB's evalfis). When no rule\n"
      "fires an output is the middle of its range (as MATLAB) and a warning counts the rows.\n"
      "Output: the columns of IN.csv as read, then one column per output, in double\n"
      "precision, numbers as the shortest decimal that reads back to the same double.");
  command->callback([options] { run_fuzzy(*options); });
}

}  // namespace ehctl::cli
