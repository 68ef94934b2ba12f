#include "commands/hil_netns.hpp"

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "commands/hil_process.hpp"
#include "errors.hpp"

namespace ehctl::cli::hil {
namespace {
namespace fs = std::filesystem;

// The PID of a name `prefix<digits>`, or -1.
long pid_of(const std::string& name, const std::string& prefix) {
  if (name.compare(0, prefix.size(), prefix) != 0 || name.size() == prefix.size() ||
      name.size() > prefix.size() + 9)
    return -1;
  for (std::size_t i = prefix.size(); i < name.size(); ++i)
    if (name[i] < '0' || name[i] > '9') return -1;
  return std::strtol(name.c_str() + prefix.size(), nullptr, 10);
}
}  // namespace

std::string namespace_name(long pid) { return "ehctl-" + std::to_string(pid); }

std::string work_folder_name(long pid) {
  return (fs::temp_directory_path() / ("ehctl-hil-" + std::to_string(pid))).string();
}

PrivateNetwork::PrivateNetwork(std::string name) : name_(std::move(name)) {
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

PrivateNetwork::~PrivateNetwork() {
  if (!created_) return;
  std::string err;
  if (run_quiet({"ip", "netns", "del", name_}, err) != 0)
    std::cerr << "warning: could not remove network namespace " << name_ << ": " << err << '\n';
}

std::vector<std::string> PrivateNetwork::exec(std::vector<std::string> argv) const {
  argv.insert(argv.begin(), {"ip", "netns", "exec", name_});
  return argv;
}

std::vector<std::string> remove_stale_runs() {
  std::vector<std::string> removed;
  std::error_code ec;
  // `ip netns list` prints "<name>" or "<name> (id: N)" per line; the names are the
  // files of /run/netns.
  for (const auto& entry : fs::directory_iterator("/run/netns", ec)) {
    const std::string name = entry.path().filename().string();
    const long pid = pid_of(name, "ehctl-");
    if (pid <= 0 || process_alive(static_cast<pid_t>(pid))) continue;
    std::string err;
    if (run_quiet({"ip", "netns", "del", name}, err) == 0) removed.push_back("namespace " + name);
  }
  for (const auto& entry : fs::directory_iterator(fs::temp_directory_path(), ec)) {
    const std::string name = entry.path().filename().string();
    const long pid = pid_of(name, "ehctl-hil-");
    if (pid <= 0 || !entry.is_directory(ec) || process_alive(static_cast<pid_t>(pid))) continue;
    fs::remove_all(entry.path(), ec);
    if (!ec) removed.push_back("folder " + entry.path().string());
  }
  return removed;
}

}  // namespace ehctl::cli::hil
