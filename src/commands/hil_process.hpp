#pragma once
// Process control for `ehctl hil`: the children it starts (the nodes, lcm-logger), each
// tied to ehctl's life, stopped and reaped by PID on every way out; and a janitor
// process that removes the run's namespace and folder if ehctl itself is killed.
#include <sys/types.h>

#include <filesystem>
#include <string>
#include <vector>

namespace ehctl::cli::hil {

/// Ctrl-C / SIGTERM seen by `ehctl hil` (set by its handler).
bool interrupted();
void install_interrupt_handlers();

/// fork + exec `argv`. The child gets SIGKILL when ehctl dies (PR_SET_PDEATHSIG), and
/// exits at once if ehctl died before that was set. Throws RunError if fork fails.
pid_t spawn(const std::vector<std::string>& argv, int stdout_fd = -1, int stderr_fd = -1);
/// Waits for `pid`: its exit status, 128 + signal if killed, -1 on error.
int wait_exit(pid_t pid);
/// Run a short command; its exit status, and its stderr in `err`.
int run_quiet(const std::vector<std::string>& argv, std::string& err);
/// A process with this PID exists (and is not a zombie).
bool process_alive(pid_t pid);

/// The processes started here; each is stopped (SIGINT, then SIGKILL after a grace
/// period) and reaped, by PID, on every way out.
class Children {
 public:
  Children() = default;
  ~Children();
  Children(const Children&) = delete;
  Children& operator=(const Children&) = delete;
  pid_t start(const std::vector<std::string>& argv);
  /// Returns the exit status; -1 if the child was not ours or already reaped.
  int stop(pid_t pid, double grace_s = 3.0);
  /// Wait for `pid` to end by itself; false if interrupted (Ctrl-C) first.
  bool wait(pid_t pid, int& exit_status);

 private:
  std::vector<pid_t> pids_;
};

/// A forked copy of ehctl that outlives it: when ehctl ends without release() (kill -9),
/// it removes the network namespace `netns` and the folder `work`. It ignores SIGINT and
/// SIGTERM (a Ctrl-C reaches the whole process group) and learns of ehctl's death by
/// the end of a pipe only ehctl holds open.
class Janitor {
 public:
  Janitor(std::string netns, std::filesystem::path work);
  ~Janitor();
  Janitor(const Janitor&) = delete;
  Janitor& operator=(const Janitor&) = delete;
  /// ehctl cleaned up itself: the janitor exits without doing anything.
  void release();

 private:
  pid_t pid_ = -1;
  int pipe_ = -1;
};

}  // namespace ehctl::cli::hil
