#pragma once
// The private network namespace of one `ehctl hil` run (ehctl-<pid>): LCM's multicast
// routed to its loopback only, removed again on every way out; and the removal of what
// an earlier run killed with SIGKILL left behind.
#include <string>
#include <vector>

namespace ehctl::cli::hil {

/// The namespace of the run whose ehctl has PID `pid`: "ehctl-<pid>".
std::string namespace_name(long pid);
/// The run's temporary folder: <tmp>/ehctl-hil-<pid>.
std::string work_folder_name(long pid);

/// `ip netns add`, loopback up with multicast and the multicast route; removed
/// again in the destructor. Throws RunError naming the step that failed.
class PrivateNetwork {
 public:
  explicit PrivateNetwork(std::string name);
  ~PrivateNetwork();
  PrivateNetwork(const PrivateNetwork&) = delete;
  PrivateNetwork& operator=(const PrivateNetwork&) = delete;
  const std::string& name() const { return name_; }
  /// `argv` run inside the namespace.
  std::vector<std::string> exec(std::vector<std::string> argv) const;

 private:
  std::string name_;
  bool created_ = false;
};

/// Namespaces ehctl-<pid> and folders ehctl-hil-<pid> whose <pid> no longer runs (left
/// by a run killed with SIGKILL before its janitor could act): removed. Returns what
/// was removed, for a note on stderr.
std::vector<std::string> remove_stale_runs();

}  // namespace ehctl::cli::hil
