#include "pil_link_host.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <vector>

#include "errors.hpp"
#include "rt_util.hpp"

namespace ehctl::bridge {
namespace {

[[noreturn]] void fail(const std::string& what) {
  throw cli::RunError("pil: " + what + (errno ? std::string(": ") + std::strerror(errno) : ""));
}

int remaining_ms(std::int64_t deadline_ns) {
  const std::int64_t left = deadline_ns - monotonic_ns();
  return left <= 0 ? 0 : int(left / 1000000 + 1);
}

}  // namespace

PilLink::PilLink(const PilLinkOptions& options) : options_(options) {
  if (!std::filesystem::exists(options_.firmware))
    throw cli::InputError("--firmware " + options_.firmware +
                          ": no such image (build examples/ecu_m4f, README \"ECU image\")");
  char tmpl[] = "/tmp/ehctl-pil-XXXXXX";
  if (!mkdtemp(tmpl)) fail("mkdtemp");
  dir_ = tmpl;
  socket_path_ = dir_ + "/uart0.sock";
  listen_fd_ = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (listen_fd_ < 0) fail("socket");
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::strncpy(addr.sun_path, socket_path_.c_str(), sizeof addr.sun_path - 1);
  if (bind(listen_fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) fail("bind");
  if (listen(listen_fd_, 1) != 0) fail("listen");

  // QEMU connects to our socket as a client; -icount shift=0: 1 instruction = 1 ns of
  // virtual time, so SysTick's 25 MHz counts instructions (1 count per 40).
  std::vector<std::string> argv{options_.qemu, "-M", "mps2-an386", "-nographic", "-monitor",
                                "none", "-icount", "shift=0", "-chardev",
                                "socket,id=uart0,path=" + socket_path_, "-serial",
                                "chardev:uart0", "-kernel", options_.firmware};
  qemu_ = fork();
  if (qemu_ < 0) fail("fork");
  if (qemu_ == 0) {
    std::vector<char*> args;
    for (auto& a : argv) args.push_back(a.data());
    args.push_back(nullptr);
    const int devnull = open("/dev/null", O_RDWR);
    if (devnull >= 0) dup2(devnull, STDIN_FILENO);
    execvp(args[0], args.data());
    std::_Exit(127);
  }
  const std::int64_t deadline =
      monotonic_ns() + static_cast<std::int64_t>(options_.connect_timeout_s * 1e9);
  pollfd p{listen_fd_, POLLIN, 0};
  while (poll(&p, 1, 100) == 0) {
    int status = 0;
    if (waitpid(qemu_, &status, WNOHANG) == qemu_) {
      qemu_ = -1;
      errno = 0;
      fail(options_.qemu + " exited before connecting (is qemu-system-arm installed?)");
    }
    if (remaining_ms(deadline) == 0) {
      errno = 0;
      fail("QEMU did not connect to " + socket_path_);
    }
  }
  fd_ = accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC);
  if (fd_ < 0) fail("accept");
  errno = 0;
  if (!next_frame(pil::FrameType::kHello, remaining_ms(deadline) * 1e-3) ||
      !pil::unpack(decoder_.payload(), decoder_.size(), hello_))
    fail("no hello frame from the image");
  if (hello_.protocol != pil::kProtocolVersion)
    fail("the image speaks link protocol " + std::to_string(hello_.protocol) + ", this host " +
         std::to_string(pil::kProtocolVersion));
  if (hello_.reference_loop_counts == 0) fail("the image's reference loop took no time");
}

PilLink::~PilLink() {
  if (fd_ >= 0) close(fd_);
  if (listen_fd_ >= 0) close(listen_fd_);
  if (qemu_ > 0) {
    kill(qemu_, SIGTERM);
    int status = 0;
    waitpid(qemu_, &status, 0);
  }
  std::error_code ec;
  std::filesystem::remove_all(dir_, ec);
}

void PilLink::send(const std::uint8_t* data, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::send(fd_, data, n, MSG_NOSIGNAL);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) fail("writing to the image's UART");
    data += w;
    n -= std::size_t(w);
  }
}

bool PilLink::next_frame(pil::FrameType type, double timeout_s) {
  const std::int64_t deadline = monotonic_ns() + static_cast<std::int64_t>(timeout_s * 1e9);
  std::uint8_t buffer[256];
  for (;;) {
    pollfd p{fd_, POLLIN, 0};
    const int r = poll(&p, 1, remaining_ms(deadline));
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return false;
    // One byte at a time: a read never takes bytes of the next frame, whose owner
    // (a later exchange) decodes them.
    const ssize_t n = read(fd_, buffer, 1);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail("the image's UART closed (QEMU exited?)");
    if (decoder_.push(buffer[0]) && decoder_.type() == type) return true;
  }
}

pil::Reply PilLink::wait_reply(pil::FrameType type, std::uint32_t seq) {
  const std::int64_t deadline =
      monotonic_ns() + static_cast<std::int64_t>(options_.reply_timeout_s * 1e9);
  for (;;) {
    errno = 0;
    if (!next_frame(type, remaining_ms(deadline) * 1e-3))
      fail("no reply from the image within " + std::to_string(options_.reply_timeout_s) + " s");
    pil::Reply reply;
    if (pil::unpack(decoder_.payload(), decoder_.size(), reply) && reply.seq == seq) return reply;
  }
}

}  // namespace ehctl::bridge
