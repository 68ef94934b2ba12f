// ehctl hil [--scenario S] [--duration SEC] [--mode lockstep|realtime] [--rt] [--seed N]
//   [--controller smc|pid|fuzzy|cascade] [--friction-comp on|off|none|steady|dynamic]
//   [--summary OUT.json] [--log OUT.lcmlog] [--params F] [--set k=v]...
//
// Launcher of the HIL bridge: a private network namespace so LCM's multicast stays on
// its loopback (hil_netns.*), controller_node and plant_node inside it (and lcm-logger
// with --log) as children tied to ehctl's life (hil_process.*), a fresh MAC key for the
// run handed over in a file only its owner can read, progress from the plant, and the
// run's summary. What an earlier run killed with SIGKILL left behind is removed first.
#include <CLI/CLI.hpp>
#include <fcntl.h>
#include <sys/random.h>
#include <sys/stat.h>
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

#include "ehb_compensator_file.hpp"
#include "commands/commands.hpp"
#include "commands/ehs_compensator.hpp"
#include "commands/hil_netns.hpp"
#include "commands/hil_process.hpp"
#include "commands/sim_output.hpp"
#include "csv.hpp"
#include "errors.hpp"
#include "number_format.hpp"
#include "parameters.hpp"
#include "pil_hil.hpp"
#include "scenario_choice.hpp"
#include "sim/ehb_rig_identification.hpp"

namespace ehctl::cli {
namespace {

namespace fs = std::filesystem;
constexpr const char* kHilLcmUrl = "udpm://239.255.76.67:7667?ttl=0";

using namespace hil;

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
  bool no_auth = false;       // --no-auth: an unauthenticated bus (benchmark baseline)
  ParamOptions params;
  std::string can;  // INTERFACE:CHANNEL of ehctl-can-gateway; empty: no CAN
  std::string compensator;  // identify rig ehb|ehs output; empty: identified on the simulated rig, cached
};

constexpr std::size_t kKeyBytes = 32;  // bridge/src/message_auth.hpp

/// A new random key in a new file only its owner may read (0600, O_EXCL).
void write_new_key(const fs::path& path, const unsigned char* key) {
  const int fd = open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) throw RunError("cannot create the key file " + path.string() + ": " + std::strerror(errno));
  const bool ok = write(fd, key, kKeyBytes) == static_cast<ssize_t>(kKeyBytes);
  close(fd);
  if (!ok) throw RunError("cannot write the key file " + path.string());
}

void random_key(unsigned char* key) {
  std::size_t got = 0;
  while (got < kKeyBytes) {
    const ssize_t n = getrandom(key + got, kKeyBytes - got, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw RunError(std::string("getrandom: ") + std::strerror(errno));
    got += static_cast<std::size_t>(n);
  }
}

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

/// `--can INTERFACE:CHANNEL`: ehctl-can-gateway between the controller's CAN frames on
/// LCM and a python-can bus. udp_multicast runs inside the namespace (its multicast
/// stays on that loopback too); any other interface (socketcan:can0, ...) is opened in
/// this namespace, where the device is, and the gateway then joins `net` for LCM.
/// With `rt`, it runs SCHED_FIFO 50 where permitted (below the nodes' 80), as the logger.
pid_t start_can_gateway(Children& children, const PrivateNetwork& net, const std::string& bus,
                        bool rt) {
  const fs::path gateway = find_node("python/ehctl_can_gateway.py");
  const char* python = std::getenv("EHCTL_PYTHON");
  std::vector<std::string> argv{python && *python ? python : "python3", gateway.string(),
                                "--lcm-url", kHilLcmUrl, "--bus", bus};
  std::string chrt_err;
  if (rt && run_quiet({"chrt", "-f", "50", "true"}, chrt_err) == 0)
    argv.insert(argv.begin(), {"chrt", "-f", "50"});
  if (bus.rfind("udp_multicast:", 0) == 0) return children.start(net.exec(argv));
  argv.insert(argv.end(), {"--netns", net.name()});
  return children.start(argv);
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

/// --log: lcm-logger records into a private folder beside the destination, moved into
/// place when it has stopped; an interrupted or failed run leaves nothing behind.
class LogInPlace {
 public:
  explicit LogInPlace(const std::string& path) : path_(path) {
    if (path_.empty()) return;
    const fs::path dest(path_);
    const fs::path folder = dest.parent_path().empty() ? fs::path(".") : dest.parent_path();
    std::string pattern = (folder / ("." + dest.filename().string() + ".tmp-XXXXXX")).string();
    if (mkdtemp(pattern.data()) == nullptr)
      throw RunError(path_ + ": cannot write the log there (" + std::strerror(errno) + ")");
    folder_ = pattern;
  }
  ~LogInPlace() {
    std::error_code ec;
    if (!folder_.empty()) fs::remove_all(folder_, ec);
  }
  LogInPlace(const LogInPlace&) = delete;
  LogInPlace& operator=(const LogInPlace&) = delete;
  std::string recording() const { return (fs::path(folder_) / "log.lcmlog").string(); }
  void commit() {
    std::error_code ec;
    fs::rename(recording(), path_, ec);
    if (ec) throw RunError(path_ + ": cannot move the log into place (" + ec.message() + ")");
  }

 private:
  std::string path_;
  std::string folder_;
};

void run_hil(const HilOptions& o) {
  check_run_duration(o.duration);
  // The combination and --params/--set checked as `ehctl sim` checks them: exit 2
  // before anything starts.
  const HilController hil_ctl = hil_controller(o.scenario, o.controller, o.friction_comp);
  const ScenarioChoice& choice = hil_ctl.choice;
  load_parameters(o.params, choice.parameter_set());
  check_outputs({{"--summary", o.summary}, {"--log", o.log}});  // before the run, not after
  const fs::path plant_bin = find_node("plant_node");
  const fs::path controller_bin = find_node(hil_ctl.node);
  if (!o.can.empty() && (choice.plant != "ehb" || o.can.find(':') == std::string::npos ||
                         o.can.front() == ':' || o.can.back() == ':'))
    throw InputError("--can " + o.can + ": INTERFACE:CHANNEL (e.g. udp_multicast:239.74.163.2, "
                     "socketcan:can0) with an ehb-* scenario");
  if (!o.can.empty() && o.controller == "pil")
    throw InputError("--can: the CAN endpoint is controller_node's, not the PIL adapter's");
  if (!o.compensator.empty() && choice.plant == "dcm")
    throw InputError("--compensator: the DC-motor scenarios compensate with the "
                     "controller.compensator parameters");

  install_interrupt_handlers();
  for (const auto& what : remove_stale_runs())
    std::cerr << "[hil] removed " << what << " of an earlier run that was killed\n";

  // The run's folder (owner only) and its janitor, before anything else exists: if
  // ehctl is killed from here on, the janitor removes the namespace and the folder.
  const fs::path work = work_folder_name(getpid());
  const std::string netns_name = namespace_name(getpid());
  if (mkdir(work.c_str(), 0700) != 0)
    throw RunError("cannot create " + work.string() + ": " + std::strerror(errno));
  struct RemoveDir {
    fs::path p;
    ~RemoveDir() {
      std::error_code ec;
      fs::remove_all(p, ec);
    }
  } remove_work{work};
  Janitor janitor(netns_name, work);

  // A fresh key per run, handed over in a file (never argv or the environment);
  // with --log also kept beside the log, for replaying it (hil_log.py replay).
  unsigned char key[kKeyBytes];
  const fs::path key_file = work / "key";
  if (!o.no_auth) {
    random_key(key);
    write_new_key(key_file, key);
    if (!o.log.empty()) {
      std::error_code ec;
      fs::remove(o.log + ".key", ec);
      write_new_key(o.log + ".key", key);
    }
    explicit_bzero(key, sizeof key);
  }

  std::vector<std::string> common{"--scenario", o.scenario, "--seed", std::to_string(o.seed),
                                  "--lcm-url", kHilLcmUrl, "--controller", choice.controller,
                                  "--friction-comp", choice.friction_comp};
  // The EHB controller's four lines, resolved here once (identified on the simulated
  // rig, cached, unless --compensator names a file) so that no node identifies.
  std::string compensator_source;
  if (choice.plant == "ehb") {
    std::string file = o.compensator;
    const auto options = ehb_scenario_options(choice, o.params, o.seed, sim::Scalar::kFloat, file);
    compensator_source = sim::ehb_compensator_source(options);
    if (file.empty()) {
      file = (work / "compensator.yaml").string();
      write_text_file(file, cli::ehb_compensator_yaml(sim::ehb_compensator(options),
                                                      {"ehctl hil: " + compensator_source}));
    }
    common.insert(common.end(), {"--compensator", file});
  } else if (choice.plant == "ehs") {
    // The EHS controller's LuGre compensator, likewise resolved once here.
    std::string file = o.compensator;
    if (file.empty()) {
      file = (work / "compensator.yaml").string();
      compensator_source = write_rig_ehs_compensator(o.params, file);
    } else {
      compensator_source = "file " + file;
    }
    common.insert(common.end(), {"--compensator", file});
  } else {
    // The DC-motor servo compensates with its parameter set's controller.compensator.
    compensator_source = "parameters (controller.compensator)";
  }
  if (!o.params.file.empty()) common.insert(common.end(), {"--params", o.params.file});
  for (const auto& s : o.params.sets) common.insert(common.end(), {"--set", s});
  if (o.rt) common.push_back("--rt");
  if (o.no_auth)
    common.push_back("--no-auth");
  else
    common.insert(common.end(), {"--key-file", key_file.string()});

  LogInPlace log_file(o.log);
  PrivateNetwork net(netns_name);
  const HostCpuTime cpu_before = host_cpu_time();
  nlohmann::json plant, controller;
  int plant_rc = 0;
  bool was_interrupted = false;
  {
    Children children;
    pid_t logger = -1;
    if (!o.log.empty()) {
      // A 4 MiB receive buffer (capped by net.core.rmem_max): lockstep runs publish as
      // fast as the loop closes, and a descheduled logger must not drop samples.
      // lcm-logger keeps LCM's default subscription queue (30 messages): starved for a
      // few ms on a loaded machine it drops samples. So it runs SCHED_FIFO 50 (below
      // the nodes' --rt 80) where permitted.
      std::vector<std::string> log_cmd{"lcm-logger", "-f", "-q", "--flush-interval=50",
                                       std::string("--lcm-url=") + kHilLcmUrl +
                                           "&recv_buf_size=4194304",
                                       log_file.recording()};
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
      while (!fs::exists(log_file.recording()) && std::chrono::steady_clock::now() < give_up &&
             !interrupted())
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      if (!fs::exists(log_file.recording())) throw RunError("lcm-logger did not create " + o.log);
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    std::vector<std::string> c{controller_bin.string()};
    c.insert(c.end(), common.begin(), common.end());
    c.insert(c.end(), {"--summary", (work / "controller.json").string()});
    pid_t gateway = -1;
    if (!o.can.empty()) {
      gateway = start_can_gateway(children, net, o.can, o.rt);
      c.push_back("--can");
    }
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
    if (o.duration > 0) p.insert(p.end(), {"--duration", format_double(o.duration)});
    const pid_t plant_pid = children.start(net.exec(p));
    if (!children.wait(plant_pid, plant_rc)) {
      was_interrupted = true;
      plant_rc = children.stop(plant_pid);  // it writes a partial summary
    }
    const int controller_rc = children.stop(controller_pid);
    if (gateway > 0 && children.stop(gateway) != 0)
      throw RunError("ehctl-can-gateway failed (--can " + o.can + "); is python-can installed "
                     "for $EHCTL_PYTHON?");
    if (logger > 0) {
      children.stop(logger);
      log_file.commit();
    }
    if (plant_rc != 0 && !was_interrupted)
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
      {"compensator_source", compensator_source},
      {"scalar", "float"},
      {"seed", o.seed},
      {"mode", o.mode},
      {"ticks", plant["ticks"]},
      {"deadline_misses", plant["deadline_misses"]},
      // ticks the plant itself began > half a period late (a host stall): the schedule slipped
      {"schedule_slips", plant["schedule_slips"]},
      {"slipped_ms", plant["slipped_ms"]},
      {"rtt_us", {{"p50", rtt["p50"]}, {"p99", rtt["p99"]}, {"p999", rtt["p999"]}, {"max", rtt["max"]}}},
      {"jitter_us", plant["jitter_us"]},
      {"watchdog_trips", plant["watchdog_trips"]},
      {"rejected_messages",
       plant["rejected_messages"].get<long long>() + controller["rejected_messages"].get<long long>()},
      {"rejected", {{"plant", plant["rejected"]}, {"controller", controller["rejected"]}}},
      {"authenticated", !o.no_auth},
      {"compute_us", controller["compute_us"]},
      // the controller's view: sensor samples it never got, and their arrival interval
      {"controller_missed_samples", controller["missed_samples"]},
      {"controller_sample_interval_us", controller["sample_interval_us"]},
      {"controller_sample_delivery_us", controller["sample_delivery_us"]},
      {"rt", {{"plant", plant["rt"]}, {"controller", controller["rt"]}}},
      {"host", {{"cpu_s", cpu_total},
                {"steal_s", steal},
                {"steal_fraction", cpu_total > 0 ? steal / cpu_total : 0.0}}},
      {"interrupted", was_interrupted},
      {"metrics", plant["metrics"]}};
  if (!o.log.empty()) {
    summary["log"] = o.log;
    if (!o.no_auth) summary["log_key"] = o.log + ".key";
  }
  if (controller.contains("can")) summary["can"] = controller["can"];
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
            << summary["deadline_misses"].dump() << "\nschedule_slips "
            << summary["schedule_slips"].dump() << " (" << num(summary["slipped_ms"])
            << " ms)\nrtt_us p50 " << num(rtt["p50"]) << " p99 "
            << num(rtt["p99"]) << " p999 " << num(rtt["p999"]) << " max " << num(rtt["max"])
            << "\njitter_us p50 " << num(plant["jitter_us"]["p50"]) << " p99 "
            << num(plant["jitter_us"]["p99"]) << " max " << num(plant["jitter_us"]["max"])
            << "\ncompute_us p50 " << num(controller["compute_us"]["p50"]) << " max "
            << num(controller["compute_us"]["max"]) << "\nwatchdog_trips "
            << summary["watchdog_trips"].dump() << "\nrejected_messages "
            << summary["rejected_messages"].dump() << "\nhost_steal_s " << num(summary["host"]["steal_s"])
            << " of " << num(summary["host"]["cpu_s"]) << " CPU-s\n";
  janitor.release();
  if (was_interrupted) throw RunError("interrupted; the partial summary is above");
}

}  // namespace

void register_hil_command(CLI::App& app) {
  auto o = std::make_shared<HilOptions>();
  CLI::App* command = app.add_subcommand(
      "hil", "Run the plant and controller processes over LCM (hardware-in-the-loop bridge)");
  std::vector<std::string> scenarios = sim::ehb_scenarios();
  for (const auto& s : sim::ehs_scenarios()) scenarios.push_back(s);
  for (const auto& s : sim::dcm_scenarios()) scenarios.push_back(s);
  command
      ->add_option("--scenario", o->scenario,
                   "ehb-rect | ehb-step | ehb-pedal (default; paper A's EHB) | ehb-can-aeb | ehs-sine | "
                   "ehs-square (paper B's EHS) | dcm-step (the DC-motor servo), as `ehctl sim`")
      ->check(CLI::IsMember(scenarios));
  command->add_option("--duration", o->duration,
                      "seconds (default: the scenario's length; longer runs repeat it)");
  command->add_option("--mode", o->mode,
                      "lockstep (default: deterministic, equals `ehctl sim --scalar float`) | "
                      "realtime (1 kHz absolute-deadline clock)")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  command->add_flag("--rt", o->rt, "ask both nodes for SCHED_FIFO + mlockall (says when refused)");
  command->add_flag("--no-auth", o->no_auth,
                    "no MAC key: messages unsigned and unchecked (the benchmark's baseline)");
  add_seed_option(*command, o->seed);
  command->add_option("--summary", o->summary, "write the summary JSON here")->type_name("OUT.json");
  command->add_option("--log", o->log, "record every LCM message with lcm-logger")
      ->type_name("OUT.lcmlog");
  command->add_option("--watchdog-ticks", o->watchdog_ticks,
                      "ticks without a valid command before the fail-safe: EHB backup mode, EHS "
                      "valve centred, DCM 0 V (default 5)")
      ->check(CLI::Range(1, 100000));
  command->add_option("--controller", o->controller,
                      "as `ehctl sim`: EHB smc (default) | pid | fuzzy; EHS pid (default) | "
                      "fuzzy | smc; DCM cascade (default); or pil: the ECU image under QEMU "
                      "(examples/ecu_m4f)");
  command->add_option("--compensator", o->compensator,
                      "EHB: the four lines to compensate with (`ehctl identify rig ehb --out`); "
                      "default: that identification run first on this plant, cached")
      ->type_name("FILE");
  command->add_option("--friction-comp", o->friction_comp,
                      "as `ehctl sim`: EHB on (default) | off; EHS none | steady (default) | "
                      "dynamic (off = none); DCM on (default) | off");
  command->add_option("--can", o->can,
                      "EHB: the pressure request comes over CAN (bridge/can/ehb.dbc): start "
                      "ehctl-can-gateway on this python-can bus, e.g. "
                      "udp_multicast:239.74.163.2 or socketcan:can0, and run the controller "
                      "with --can")
      ->type_name("INTERFACE:CHANNEL");
  add_param_options(*command, o->params);
  command->footer(
      "Needs root (or CAP_SYS_ADMIN) for the private network namespace ehctl-<pid>; LCM\n"
      "traffic (udpm://239.255.76.67:7667?ttl=0) never leaves its loopback. The nodes\n"
      "plant_node and controller_node also run on their own with --lcm-url. EHB channels\n"
      "EHCTL_EHB_{SENSORS,COMMAND,PLANT_STATUS} (mode 3: backup), EHS\n"
      "EHCTL_EHS_{SENSORS,COMMAND,PLANT_STATUS} (mode 1: valve centred), DCM\n"
      "EHCTL_DCM_{SENSORS,COMMAND,PLANT_STATUS} (mode 1: 0 V), all\n"
      "EHCTL_CONTROLLER_STATUS. Every message is signed with a key made for the run\n"
      "(HMAC-SHA-256, 128 bits; --log OUT keeps it in OUT.key, mode 0600).\n"
      "Summary: {ticks, deadline_misses, rtt_us{p50,p99,p999,max}, watchdog_trips,\n"
      "rejected_messages, metrics{...as in sim}} plus jitter, compute time and rt status.");
  command->callback([o] { run_hil(*o); });
}

}  // namespace ehctl::cli
