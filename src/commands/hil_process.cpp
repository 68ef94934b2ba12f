#include "commands/hil_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <thread>

#include "errors.hpp"

namespace ehctl::cli::hil {
namespace {
volatile sig_atomic_t g_interrupted = 0;
void on_interrupt(int) { g_interrupted = 1; }

int decode(int status) { return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status); }
}  // namespace

bool interrupted() { return g_interrupted != 0; }

void install_interrupt_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_interrupt;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

pid_t spawn(const std::vector<std::string>& argv, int stdout_fd, int stderr_fd) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw RunError(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    // Die with ehctl; the signal survives exec of `ip netns exec`, `chrt` and the node
    // (none is set-uid). ehctl may have died before it was set: check.
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(127);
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
  return decode(status);
}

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

bool process_alive(pid_t pid) {
  if (pid <= 0 || (kill(pid, 0) != 0 && errno == ESRCH)) return false;
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return false;
  const auto close_paren = line.rfind(')');
  return close_paren == std::string::npos || close_paren + 2 >= line.size() ||
         line[close_paren + 2] != 'Z';
}

Children::~Children() {
  for (auto it = pids_.rbegin(); it != pids_.rend(); ++it) stop(*it);
}

pid_t Children::start(const std::vector<std::string>& argv) {
  const pid_t pid = spawn(argv);
  pids_.push_back(pid);
  return pid;
}

int Children::stop(pid_t pid, double grace_s) {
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

bool Children::wait(pid_t pid, int& exit_status) {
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

Janitor::Janitor(std::string netns, std::filesystem::path work) {
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) throw RunError(std::string("pipe: ") + std::strerror(errno));
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid < 0) throw RunError(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    signal(SIGINT, SIG_IGN);
    signal(SIGTERM, SIG_IGN);
    close(fds[1]);
    char byte = 0;
    ssize_t n;
    while ((n = read(fds[0], &byte, 1)) < 0 && errno == EINTR) {
    }
    if (n == 1) _exit(0);  // released: ehctl cleaned up itself
    // ehctl is gone; its children died with it (PR_SET_PDEATHSIG).
    std::string err;
    if (!netns.empty()) run_quiet({"ip", "netns", "del", netns}, err);
    std::error_code ec;
    std::filesystem::remove_all(work, ec);
    _exit(0);
  }
  close(fds[0]);
  pid_ = pid;
  pipe_ = fds[1];
}

void Janitor::release() {
  if (pipe_ < 0) return;
  const char byte = 1;
  while (write(pipe_, &byte, 1) < 0 && errno == EINTR) {
  }
  close(pipe_);
  pipe_ = -1;
  wait_exit(pid_);
}

Janitor::~Janitor() {
  if (pipe_ >= 0) {  // an exception on the way out: let it clean up
    close(pipe_);
    wait_exit(pid_);
  }
}

}  // namespace ehctl::cli::hil
