// ehctl fuzzy --fis FILE.fis --inputs IN.csv --out OUT.csv
#include <CLI/CLI.hpp>

#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands/commands.hpp"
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
};

void run_fuzzy(const FuzzyOptions& options) {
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
  command->add_option("--fis", options->fis, "MATLAB .fis file (Mamdani); '-' = standard input")
      ->required()
      ->type_name("FILE.fis");
  command
      ->add_option("--inputs", options->inputs,
                   "input CSV with one column per input, named as in the .fis file; "
                   "'-' = standard input")
      ->required()
      ->type_name("IN.csv");
  command->add_option("--out", options->out, "output CSV; '-' = standard output")
      ->required()
      ->type_name("OUT.csv");
  command->footer(
      "Supported .fis: Type='mamdani'; AndMethod 'min'|'prod'; OrMethod 'max'|'probor';\n"
      "ImpMethod 'min'|'prod'; AggMethod 'max'; DefuzzMethod 'centroid'; MFs 'trimf' [a b c]\n"
      "and 'trapmf' [a b c d]; rules 'i1 i2 ..., o1 ... (weight) : 1|2' (0 = don't care,\n"
      "a negative antecedent = NOT, 1 = AND, 2 = OR). Anything else is an error naming the\n"
      "file and line (exit 2).\n"
      "Evaluation: inputs are clamped to their ranges; the centroid is computed exactly\n"
      "over the output range (no sampling, so it differs from MATLAB's 101-point evalfis by\n"
      "up to ~1e-3 of the range). When no rule fires an output is the middle of its range\n"
      "(as MATLAB) and a warning counts the rows.\n"
      "Output: the columns of IN.csv as read, then one column per output, in double\n"
      "precision, numbers as the shortest decimal that reads back to the same double.");
  command->callback([options] { run_fuzzy(*options); });
}

}  // namespace ehctl::cli
