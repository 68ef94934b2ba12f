// ehctl reproduce ehb|ehs|all --out DIR: the papers' experiments, our figures beside
// theirs in DIR/report.md, the traces as CSV and the plots as PNG.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "commands/commands.hpp"
#include "commands/reproduce_report.hpp"
#include "commands/sim_output.hpp"
#include "csv.hpp"
#include "errors.hpp"
#include "parameters.hpp"
#include "sim/ehb_scenario.hpp"
#include "sim/ehs_scenario.hpp"

#ifndef EHCTL_SOURCE_DIR
#define EHCTL_SOURCE_DIR "."
#endif

namespace ehctl::cli {

std::string fmt(double value, const char* format) {
  if (!std::isfinite(value)) return "n/a";
  char text[64];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

std::string percent_lower(double with, double without) {
  return fmt(100.0 * (1.0 - with / without), "%.1f %%");
}

std::string pct(double recovered, double truth) {
  return fmt(100.0 * (recovered - truth) / truth, "%+.1f %%");
}

namespace {

void make_plots(const std::filesystem::path& dir) {
  const char* python = std::getenv("EHCTL_PYTHON");
  const char* script = std::getenv("EHCTL_PLOT_SCRIPT");
  const std::string py = python ? python : "python3";
  const std::string sc = script ? script : EHCTL_SOURCE_DIR "/scripts/plot_reproduce.py";
  const std::string command = "\"" + py + "\" \"" + sc + "\" \"" + dir.string() + "\"";
  if (std::system(command.c_str()) != 0) {
    throw RunError("plotting failed: `" + command +
                   "` (needs matplotlib; set EHCTL_PYTHON to a python that has it, e.g. "
                   ".venv/bin/python; report.md and the CSVs are written, or use --no-plots)");
  }
}

void run_reproduce(const ReproduceOptions& opt) {
  if (opt.which != "ehb" && opt.which != "ehs" && opt.which != "all")
    throw InputError("unknown experiment set '" + opt.which + "' (ehb, ehs, all)");
  const std::filesystem::path dir(opt.out);
  check_output_folder(dir.string());
  std::ostringstream md;
  md << "# ehctl: the papers' results reproduced in simulation\n\n";
  if (opt.which != "ehs") reproduce_ehb(opt, dir, md);
  if (opt.which != "ehb") reproduce_ehs(opt, dir, md);
  write_text_file((dir / "report.md").string(), md.str());
  if (opt.plots) make_plots(dir);
  std::cout << "wrote " << (dir / "report.md").string() << '\n';
}

}  // namespace

void register_reproduce_command(CLI::App& app) {
  auto options = std::make_shared<ReproduceOptions>();
  CLI::App* command =
      app.add_subcommand("reproduce", "Run the papers' experiments; write report.md, CSVs, PNGs");
  command->add_option("which", options->which, "ehb (paper A) | ehs (paper B) | all")->required();
  command->add_option("--out", options->out, "output directory")->required()->type_name("DIR");
  add_seed_option(*command, options->seed);
  command->add_option("--seeds", options->seeds,
                      "EHB: every closed-loop figure as mean ± standard error over these seeds "
                      "(default 1-20; parallel over $EHCTL_JOBS threads); traces are the first "
                      "seed's")
      ->type_name("A-B");
  command->add_option("--sweep-seeds", options->sweep_seeds,
                      "EHB: the float table's seed sweep over seeds 1..N (default 20)")
      ->check(CLI::Range(2, 1000))
      ->type_name("N");
  command->add_flag("!--no-plots", options->plots, "skip the PNGs (no matplotlib needed)");
  add_param_options(*command, options->params);
  command->footer(
      "Plots are drawn by scripts/plot_reproduce.py with $EHCTL_PYTHON (default python3; "
      "needs matplotlib). $EHCTL_PLOT_SCRIPT overrides the script path.");
  command->callback([options] { run_reproduce(*options); });
}

}  // namespace ehctl::cli
