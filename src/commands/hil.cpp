// ehctl hil [--scenario S] [--duration SEC] [--mode lockstep|realtime] [--rt] [--seed N]
//   [--controller smc|pid|fuzzy] [--friction-comp on|off|none|steady|dynamic]
//   [--summary OUT.json] [--log OUT.lcmlog] [--params F] [--set k=v]...
//
// Launcher of the HIL bridge (DESIGN §4, §8): a private network namespace so LCM's
// multicast stays on its loopback, controller_node and plant_node inside it (and
// lcm-logger with --log), progress from the plant, a clean stop (signals to the PIDs
// started here only), the namespace removed on every path out.
#include <CLI/CLI.hpp>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "commands/commands.hpp"
#include "commands/sim_output.hpp"
#include "csv.hpp"
#include "errors.hpp"
#include "parameters.hpp"
#include "pil_hil.hpp"
#include "scenario_choice.hpp"

namespace ehctl::cli {
namespace {

namespace fs = std::filesystem;
constexpr const char* kHilLcmUrl = "udpm://239.255.76.67:7667?ttl=0";

volatile sig_atomic_t g_interrupted = 0;
void on_interrupt(int) { g_interrupted = 1; }

struct HilOptions {
  std::string scenario = "ehb-pedal";
  double duration = 0;
  std::string mode = "lockstep";
  bool rt = false;
  std::uint64_t seed = 1;
  std::string summary;
  std::string log;
  int watchdog_ticks = 5;
  std::string controller;     // empty: the scenario's default, as `ehctl sim`
  std::string friction_comp;  // empty: the scenario's default, as `ehctl sim`
  ParamOptions params;
};

pid_t spawn(const std::vector<std::string>& argv, int stdout_fd = -1, int stderr_fd = -1) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) throw RunError(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    if (stdout_fd >= 0) dup2(stdout_fd, STDOUT_FILENO);
    if (stderr_fd >= 0) dup2(stderr_fd, STDERR_FILENO);
    execvp(args[0], args.data());
    std::fprintf(stderr, "error: cannot run %s: %s\n", args[0], std::strerror(errno));
    _exit(127);
  }
  return pid;
}

int wait_exit(pid_t pid) {
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

/// Run a short command; its exit status, and its stderr in `err`.
int run_quiet(const std::vector<std::string>& argv, std::string& err) {
  char path[] = "/tmp/ehctl-hil-XXXXXX";
  const int fd = mkstemp(path);
  const pid_t pid = spawn(argv, -1, fd);
  const int rc = wait_exit(pid);
  std::ifstream in(path);
  err.assign(std::istreambuf_iterator<char>(in), {});
  close(fd);
  unlink(path);
  while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
  return rc;
}

/// `ip netns add`, loopback up with multicast and the multicast route; removed
/// again in the destructor.
class PrivateNetwork {
 public:
  PrivateNetwork() : name_("ehctl-" + std::to_string(getpid())) {
    std::string err;
    if (run_quiet({"ip", "netns", "add", name_}, err) != 0) {
      throw RunError("cannot create the network namespace " + name_ + " (ip netns add: " + err +
                     "); `ehctl hil` needs root or CAP_SYS_ADMIN. Without it, run plant_node "
                     "and controller_node yourself with --lcm-url");
    }
    created_ = true;
    for (const std::vector<std::string>& step :
         {std::vector<std::string>{"ip", "-n", name_, "link", "set", "lo", "up"},
          {"ip", "-n", name_, "link", "set", "lo", "multicast", "on"},
          {"ip", "-n", name_, "route", "add", "224.0.0.0/4", "dev", "lo"}}) {
      if (run_quiet(step, err) != 0)
        throw RunError("setting up " + name_ + " failed (" + step[3] + " " + step[4] + ": " + err + ")");
    }
  }
  ~PrivateNetwork() {
    if (!created_) return;
    std::string err;
    if (run_quiet({"ip", "netns", "del", name_}, err) != 0)
      std::cerr << "warning: could not remove network namespace " << name_ << ": " << err << '\n';
  }
  PrivateNetwork(const PrivateNetwork&) = delete;
  PrivateNetwork& operator=(const PrivateNetwork&) = delete;
  const std::string& name() const { return name_; }
  std::vector<std::string> exec(std::vector<std::string> argv) const {
    argv.insert(argv.begin(), {"ip", "netns", "exec", name_});
    return argv;
  }

 private:
  std::string name_;
  bool created_ = false;
};

/// The processes started here; each is stopped (SIGINT, then SIGKILL after a grace
/// period) and reaped, by PID, on every way out.
class Children {
 public:
  ~Children() {
    for (auto it = pids_.rbegin(); it != pids_.rend(); ++it) stop(*it);
  }
  pid_t start(const std::vector<std::string>& argv) {
    const pid_t pid = spawn(argv);
    pids_.push_back(pid);
    return pid;
  }
  /// Returns the exit status; -1 if the child was not ours or already reaped.
  int stop(pid_t pid, double grace_s = 3.0) {
    auto it = std::find(pids_.begin(), pids_.end(), pid);
    if (it == pids_.end()) return -1;
    pids_.erase(it);
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) return decode(status);
    kill(pid, SIGINT);
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::duration<double>(grace_s);
    while (std::chrono::steady_clock::now() < give_up) {
      if (waitpid(pid, &status, WNOHANG) == pid) return decode(status);
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    kill(pid, SIGKILL);
    waitpid(pid, &status, 0);
    return decode(status);
  }
  /// Wait for `pid` to end by itself; false if interrupted (Ctrl-C) first.
  bool wait(pid_t pid, int& exit_status) {
    int status = 0;
    for (;;) {
      const pid_t r = waitpid(pid, &status, WNOHANG);
      if (r == pid) {
        pids_.erase(std::find(pids_.begin(), pids_.end(), pid));
        exit_status = decode(status);
        return true;
      }
      if (g_interrupted) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }

 private:
  static int decode(int status) {
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
  std::vector<pid_t> pids_;
};

fs::path find_node(const std::string& name) {
  std::vector<fs::path> dirs;
  if (const char* env = std::getenv("EHCTL_BRIDGE_DIR")) dirs.emplace_back(env);
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    dirs.push_back(self.parent_path().parent_path() / "bridge");  // build tree
    dirs.push_back(self.parent_path());                          // installed
  }
  for (const auto& d : dirs)
    if (fs::exists(d / name)) return d / name;
  throw RunError(name + " not found (looked in $EHCTL_BRIDGE_DIR, <ehctl>/../bridge and next to "
                        "ehctl); build with -DEHCTL_BUILD_BRIDGE=ON");
}

// Host CPU time from /proc/stat's "cpu" line [s]: total and stolen by the hypervisor.
// On a VM, stolen bursts stall even a pinned SCHED_FIFO node: the summary reports
// them beside the deadline misses so a run can be judged. Zero where unreadable.
struct HostCpuTime {
  double total_s = 0, steal_s = 0;
};

HostCpuTime host_cpu_time() {
  std::ifstream in("/proc/stat");
  std::string label;
  HostCpuTime t;
  if (!(in >> label) || label != "cpu") return t;
  const double tick = double(sysconf(_SC_CLK_TCK));
  long long v[8] = {};  // user nice system idle iowait irq softirq steal
  for (auto& x : v)
    if (!(in >> x)) return t;
  for (long long x : v) t.total_s += double(x) / tick;
  t.steal_s = double(v[7]) / tick;
  return t;
}

nlohmann::json read_json(const fs::path& path, const char* what) {
  std::ifstream in(path);
  if (!in) throw RunError(std::string(what) + " wrote no summary (" + path.string() + ")");
  try {
    return nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    throw RunError(std::string(what) + " summary unreadable: " + e.what());
  }
}

void run_hil(const HilOptions& o) {
  if (!(o.duration >= 0)) throw InputError("--duration must be >= 0");
  // The combination and --params/--set checked as `ehctl sim` checks them: exit 2
  // before anything starts.
  const HilController hil_ctl = hil_controller(o.scenario, o.controller, o.friction_comp);
  const ScenarioChoice& choice = hil_ctl.choice;
  load_parameters(o.params, choice.parameter_set());
  const fs::path plant_bin = find_node("plant_node");
  const fs::path controller_bin = find_node(hil_ctl.node);

  struct sigaction sa {};
  sa.sa_handler = on_interrupt;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);

  const fs::path work = fs::temp_directory_path() / ("ehctl-hil-" + std::to_string(getpid()));
  fs::create_directories(work);
  struct RemoveDir {
    fs::path p;
    ~RemoveDir() {
      std::error_code ec;
      fs::remove_all(p, ec);
    }
  } remove_work{work};

  std::vector<std::string> common{"--scenario", o.scenario, "--seed", std::to_string(o.seed),
                                  "--lcm-url", kHilLcmUrl, "--controller", choice.controller,
                                  "--friction-comp", choice.friction_comp};
  if (!o.params.file.empty()) common.insert(common.end(), {"--params", o.params.file});
  for (const auto& s : o.params.sets) common.insert(common.end(), {"--set", s});
  if (o.rt) common.push_back("--rt");

  PrivateNetwork net;
  const HostCpuTime cpu_before = host_cpu_time();
  nlohmann::json plant, controller;
  int plant_rc = 0;
  bool interrupted = false;
  {
    Children children;
    pid_t logger = -1;
    if (!o.log.empty()) {
      // A 4 MiB receive buffer (capped by net.core.rmem_max): lockstep runs publish as
      // fast as the loop closes, and a descheduled logger must not drop samples.
      // lcm-logger keeps LCM's default subscription queue (30 messages): starved for a
      // few ms on a loaded machine it drops samples. So it runs SCHED_FIFO 50 (below
      // the nodes' --rt 80) where permitted.
      std::error_code ec;
      fs::remove(o.log, ec);
      std::vector<std::string> log_cmd{"lcm-logger", "-f", "-q", "--flush-interval=50",
                                       std::string("--lcm-url=") + kHilLcmUrl +
                                           "&recv_buf_size=4194304",
                                       o.log};
      std::string chrt_err;
      if (run_quiet({"chrt", "-f", "50", "true"}, chrt_err) == 0)
        log_cmd.insert(log_cmd.begin(), {"chrt", "-f", "50"});
      else
        std::cerr << "[hil] lcm-logger runs SCHED_OTHER (chrt -f refused: " << chrt_err
                  << "); on a loaded machine it may drop messages\n";
      logger = children.start(net.exec(log_cmd));
      // Subscribed once it has created its file; the plant starts after the controller's
      // first heartbeat, so tick 0 is in the log.
      const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(5);
      while (!fs::exists(o.log) && std::chrono::steady_clock::now() < give_up && !g_interrupted)
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      if (!fs::exists(o.log)) throw RunError("lcm-logger did not create " + o.log);
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    std::vector<std::string> c{controller_bin.string()};
    c.insert(c.end(), common.begin(), common.end());
    c.insert(c.end(), {"--summary", (work / "controller.json").string()});
    // --rt on two or more CPUs: plant on CPU 0, controller (and their LCM receive
    // threads) on CPU 1, so neither waits for the other's core.
    const bool pin = o.rt && sysconf(_SC_NPROCESSORS_ONLN) >= 2;
    if (pin) c.insert(c.end(), {"--cpu", "1"});
    const pid_t controller_pid = children.start(net.exec(c));

    std::vector<std::string> p{plant_bin.string()};
    p.insert(p.end(), common.begin(), common.end());
    p.insert(p.end(), {"--mode", o.mode, "--summary", (work / "plant.json").string(), "--progress",
                       "--watchdog-ticks", std::to_string(o.watchdog_ticks)});
    if (pin) p.insert(p.end(), {"--cpu", "0"});
    p.insert(p.end(), hil_ctl.plant_args.begin(), hil_ctl.plant_args.end());
    if (o.duration > 0) p.insert(p.end(), {"--duration", std::to_string(o.duration)});
    const pid_t plant_pid = children.start(net.exec(p));
    if (!children.wait(plant_pid, plant_rc)) {
      interrupted = true;
      plant_rc = children.stop(plant_pid);  // it writes a partial summary
    }
    const int controller_rc = children.stop(controller_pid);
    if (logger > 0) children.stop(logger);
    if (plant_rc != 0 && !interrupted)
      throw RunError("plant_node failed (exit " + std::to_string(plant_rc) + ")");
    if (controller_rc != 0)
      throw RunError("controller_node failed (exit " + std::to_string(controller_rc) + ")");
    plant = read_json(work / "plant.json", "plant_node");
    controller = read_json(work / "controller.json", "controller_node");
  }

  const HostCpuTime cpu_after = host_cpu_time();
  const double cpu_total = cpu_after.total_s - cpu_before.total_s;
  const double steal = cpu_after.steal_s - cpu_before.steal_s;
  auto rtt = plant["rtt_us"];
  nlohmann::json summary = {
      {"scenario", o.scenario},
      {"controller", choice.controller},
      {"friction_comp", choice.friction_comp},
      {"scalar", "float"},
      {"seed", o.seed},
      {"mode", o.mode},
      {"ticks", plant["ticks"]},
      {"deadline_misses", plant["deadline_misses"]},
      // of which the plant itself started the tick > half a period late (a host stall)
      {"deadline_misses_late_start", plant["deadline_misses_late_start"]},
      {"rtt_us", {{"p50", rtt["p50"]}, {"p99", rtt["p99"]}, {"p999", rtt["p999"]}, {"max", rtt["max"]}}},
      {"jitter_us", plant["jitter_us"]},
      {"watchdog_trips", plant["watchdog_trips"]},
      {"rejected_messages",
       plant["rejected_messages"].get<long long>() + controller["rejected_messages"].get<long long>()},
      {"rejected", {{"plant", plant["rejected"]}, {"controller", controller["rejected"]}}},
      {"compute_us", controller["compute_us"]},
      // the controller's view: sensor samples it never got, and their arrival interval
      {"controller_missed_samples", controller["missed_samples"]},
      {"controller_sample_interval_us", controller["sample_interval_us"]},
      {"rt", {{"plant", plant["rt"]}, {"controller", controller["rt"]}}},
      {"host", {{"cpu_s", cpu_total},
                {"steal_s", steal},
                {"steal_fraction", cpu_total > 0 ? steal / cpu_total : 0.0}}},
      {"interrupted", interrupted},
      {"metrics", plant["metrics"]}};
  if (!o.log.empty()) summary["log"] = o.log;
  add_pil_summary(controller, summary, std::cout);
  if (!o.summary.empty()) write_text_file(o.summary, summary.dump(2) + "\n");
  print_metrics(std::cout, summary);
  auto num = [](const nlohmann::json& v) {
    char t[32];
    if (v.is_null()) return std::string("n/a");
    std::snprintf(t, sizeof t, "%.6g", v.get<double>());
    return std::string(t);
  };
  std::cout << "mode " << o.mode << "\nticks " << summary["ticks"].dump() << "\ndeadline_misses "
            << summary["deadline_misses"].dump() << " (plant late: "
            << summary["deadline_misses_late_start"].dump() << ")\nrtt_us p50 " << num(rtt["p50"]) << " p99 "
            << num(rtt["p99"]) << " p999 " << num(rtt["p999"]) << " max " << num(rtt["max"])
            << "\njitter_us p50 " << num(plant["jitter_us"]["p50"]) << " p99 "
            << num(plant["jitter_us"]["p99"]) << " max " << num(plant["jitter_us"]["max"])
            << "\ncompute_us p50 " << num(controller["compute_us"]["p50"]) << " max "
            << num(controller["compute_us"]["max"]) << "\nwatchdog_trips "
            << summary["watchdog_trips"].dump() << "\nrejected_messages "
            << summary["rejected_messages"].dump() << "\nhost_steal_s " << num(summary["host"]["steal_s"])
            << " of " << num(summary["host"]["cpu_s"]) << " CPU-s\n";
  if (interrupted) throw RunError("interrupted; the partial summary is above");
}

}  // namespace

void register_hil_command(CLI::App& app) {
  auto o = std::make_shared<HilOptions>();
  CLI::App* command = app.add_subcommand(
      "hil", "Run the plant and controller processes over LCM (hardware-in-the-loop bridge)");
  std::vector<std::string> scenarios = sim::ehb_scenarios();
  for (const auto& s : sim::ehs_scenarios()) scenarios.push_back(s);
  command
      ->add_option("--scenario", o->scenario,
                   "ehb-rect | ehb-step | ehb-pedal (default; paper A's EHB) | ehs-sine | "
                   "ehs-square (paper B's EHS), as `ehctl sim`")
      ->check(CLI::IsMember(scenarios));
  command->add_option("--duration", o->duration,
                      "seconds (default: the scenario's length; longer runs repeat it)");
  command->add_option("--mode", o->mode,
                      "lockstep (default: deterministic, equals `ehctl sim --scalar float`) | "
                      "realtime (1 kHz absolute-deadline clock)")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  command->add_flag("--rt", o->rt, "ask both nodes for SCHED_FIFO + mlockall (says when refused)");
  command->add_option("--seed", o->seed, "seed of the sensor noise (default 1)");
  command->add_option("--summary", o->summary, "write the summary JSON here")->type_name("OUT.json");
  command->add_option("--log", o->log, "record every LCM message with lcm-logger")
      ->type_name("OUT.lcmlog");
  command->add_option("--watchdog-ticks", o->watchdog_ticks,
                      "ticks without a valid command before the fail-safe: EHB backup mode, EHS "
                      "valve centred (default 5)")
      ->check(CLI::Range(1, 100000));
  command->add_option("--controller", o->controller,
                      "as `ehctl sim`: EHB smc (default) | pid | fuzzy; EHS pid (default) | "
                      "fuzzy | smc; or pil: the ECU image under QEMU (examples/ecu_m4f)");
  command->add_option("--friction-comp", o->friction_comp,
                      "as `ehctl sim`: EHB on (default) | off; EHS none | steady (default) | "
                      "dynamic (off = none)");
  add_param_options(*command, o->params);
  command->footer(
      "Needs root (or CAP_SYS_ADMIN) for the private network namespace ehctl-<pid>; LCM\n"
      "traffic (udpm://239.255.76.67:7667?ttl=0) never leaves its loopback. The nodes\n"
      "plant_node and controller_node also run on their own with --lcm-url. EHB channels\n"
      "EHCTL_SENSORS / EHCTL_COMMAND, EHS EHCTL_EHS_SENSORS / EHCTL_EHS_COMMAND; both\n"
      "EHCTL_PLANT_STATUS (mode 0 active, 3 fail-safe) and EHCTL_CONTROLLER_STATUS.\n"
      "Summary: {ticks, deadline_misses, rtt_us{p50,p99,p999,max}, watchdog_trips,\n"
      "rejected_messages, metrics{...as in sim}} plus jitter, compute time and rt status.");
  command->callback([o] { run_hil(*o); });
}

}  // namespace ehctl::cli
