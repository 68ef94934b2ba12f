// ehctl campaign SPEC.yaml [--out DIR] [--scheduler tcp://HOST:PORT] [--workers N]
//   [--batch N] [--worker-ehctl PATH] [--fresh] [--no-plots] [--check]
//
// Monte Carlo / grid validation campaigns over `ehctl sim`. This command checks its
// command line and then becomes (execv) the Python driver scripts/campaign/campaign.py,
// passing its own binary as --ehctl so that every run uses this very build. The
// driver is Python because the work is orchestration (YAML with line marks, a process
// pool or a Dask cluster, Parquet, plots), none of it real-time or numeric.
#include <CLI/CLI.hpp>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <regex>
#include <string>
#include <vector>

#include "commands/commands.hpp"
#include "errors.hpp"

#ifndef EHCTL_SOURCE_DIR
#define EHCTL_SOURCE_DIR "."
#endif

namespace ehctl::cli {
namespace {

namespace fs = std::filesystem;

struct CampaignOptions {
  std::string spec;
  std::string out;
  std::string scheduler;
  int workers = 0;
  int batch = 0;
  std::string worker_ehctl;
  bool fresh = false;
  bool plots = true;
  bool check = false;
};

// $EHCTL_PYTHON, else the source tree's .venv python (it has numpy, pyarrow, dask),
// else python3 from PATH.
std::string python_interpreter() {
  if (const char* python = std::getenv("EHCTL_PYTHON"); python && *python) return python;
  const fs::path venv = fs::path(EHCTL_SOURCE_DIR) / ".venv" / "bin" / "python";
  if (access(venv.c_str(), X_OK) == 0) return venv.string();
  return "python3";
}

void run_campaign(const CampaignOptions& o) {
  std::error_code ec;
  if (!fs::is_regular_file(o.spec, ec))
    throw InputError(o.spec + ": no such campaign spec (a YAML file; see examples/campaigns/)");
  if (!o.scheduler.empty() &&
      !std::regex_match(o.scheduler, std::regex(R"((tcp|tls)://[^\s:/]+:[0-9]{1,5})")))
    throw InputError("--scheduler " + o.scheduler + ": expected tcp://HOST:PORT");
  if (!o.scheduler.empty() && o.workers != 0)
    throw InputError("--workers sizes the local pool; with --scheduler the cluster has its own");
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw RunError("cannot find this ehctl binary (/proc/self/exe): " + ec.message());
  const char* script_env = std::getenv("EHCTL_CAMPAIGN_SCRIPT");
  const std::string script =
      script_env && *script_env ? script_env : EHCTL_SOURCE_DIR "/scripts/campaign/campaign.py";
  const std::string out = o.out.empty() ? "out/campaigns/" + fs::path(o.spec).stem().string() : o.out;

  std::vector<std::string> argv = {python_interpreter(), script, o.spec,
                                   "--ehctl", self.string(), "--out", out};
  if (!o.scheduler.empty()) argv.insert(argv.end(), {"--scheduler", o.scheduler});
  if (o.workers) argv.insert(argv.end(), {"--workers", std::to_string(o.workers)});
  if (o.batch) argv.insert(argv.end(), {"--batch", std::to_string(o.batch)});
  if (!o.worker_ehctl.empty()) argv.insert(argv.end(), {"--worker-ehctl", o.worker_ehctl});
  if (o.fresh) argv.emplace_back("--fresh");
  if (!o.plots) argv.emplace_back("--no-plots");
  if (o.check) argv.emplace_back("--check");

  std::vector<char*> args;
  for (auto& a : argv) args.push_back(a.data());
  args.push_back(nullptr);
  execvp(args[0], args.data());
  throw RunError("cannot run the campaign driver `" + argv[0] + " " + script + "`: " +
                 std::strerror(errno) +
                 " (set EHCTL_PYTHON to a python with numpy, pyyaml, pyarrow, matplotlib and, "
                 "for --scheduler, dask distributed: scripts/install-deps.sh makes .venv)");
}

}  // namespace

void register_campaign_command(CLI::App& app) {
  auto o = std::make_shared<CampaignOptions>();
  CLI::App* command = app.add_subcommand(
      "campaign", "Run a Monte Carlo or grid campaign of `ehctl sim` runs (local pool or Dask)");
  command->add_option("spec", o->spec, "campaign spec (YAML), e.g. examples/campaigns/*.yaml")
      ->required()
      ->type_name("SPEC.yaml");
  command->add_option("--out", o->out, "output directory (default out/campaigns/<spec name>)")
      ->type_name("DIR");
  command->add_option("--scheduler", o->scheduler,
                      "run on this Dask distributed scheduler instead of the local pool")
      ->type_name("tcp://HOST:PORT");
  command->add_option("--workers", o->workers, "local pool size (default: the number of cores)")
      ->check(CLI::Range(1, 4096));
  command->add_option("--batch", o->batch, "runs per task (default: from the run count)")
      ->check(CLI::Range(1, 100000));
  command->add_option("--worker-ehctl", o->worker_ehctl,
                      "the ehctl binary the runs use, as the workers see it (default: this one)")
      ->type_name("PATH");
  command->add_flag("--fresh", o->fresh, "discard DIR's journal and start again");
  command->add_flag("!--no-plots", o->plots, "skip the PNGs");
  command->add_flag("--check", o->check, "check the spec, print the plan, run nothing");
  command->footer(
      "Writes DIR/runs.parquet and runs.csv (one row per run: drawn parameters, every metric,\n"
      "status), DIR/summary.md and summary.json (quantiles, sensitivity, the worst run of each\n"
      "metric with the `ehctl sim` command line that reproduces it), DIR/plots/*.png.\n"
      "Finished rows go to DIR/journal.jsonl as they arrive: the same command again, after an\n"
      "interruption, runs only the missing rows. The driver is scripts/campaign/campaign.py,\n"
      "run with $EHCTL_PYTHON (default: the source tree's .venv/bin/python, else python3);\n"
      "$EHCTL_CAMPAIGN_SCRIPT overrides the script. Spec errors exit 2 with SPEC:LINE:COL.");
  command->callback([o] { run_campaign(*o); });
}

}  // namespace ehctl::cli
