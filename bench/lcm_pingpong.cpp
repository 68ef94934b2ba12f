// Raw-LCM ping-pong: the floor under the HIL bridge's round trip. One process
// forks a "pong" child that answers each ping; pings carry the sensor message's
// size and pongs the command's, paced at 1 kHz on the same absolute-deadline clock
// as plant_node. Run it where the bridge runs (inside a private network namespace):
//   bench/lcm_pingpong [--count N] [--rate-hz R] [--lcm-url URL] [--rt]
// Prints the round-trip percentiles [µs].
#include <lcm/lcm-cpp.hpp>
#include <poll.h>
#include <sched.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

namespace {
// Encoded sizes of lcmt_ehb_sensors and lcmt_ehb_command (fingerprint included, and
// the freshness value and MAC, 8 + 16, that end every message):
// 8 + 8+8+1+8+8+8+8+1+32 + 24 = 114 and 8 + 8+8+8+8+8+1+4 + 24 = 77.
constexpr int kPingSize = 114;
constexpr int kPongSize = 77;

std::int64_t now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return std::int64_t(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

// As `ehctl hil --rt` sets up its nodes: SCHED_FIFO 80, memory locked, 1 ns timer
// slack, the plant side (ping) on CPU 0 and the controller side (pong) on CPU 1.
void rt(int cpu) {
  prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);
  sched_param sp{};
  sp.sched_priority = 80;
  if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0) std::perror("SCHED_FIFO");
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) std::perror("mlockall");
  if (cpu < sysconf(_SC_NPROCESSORS_ONLN)) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cpu, &set);
    if (sched_setaffinity(0, sizeof set, &set) != 0) std::perror("sched_setaffinity");
  }
}

struct Pong {
  lcm::LCM* lcm;
  std::vector<std::uint8_t> reply = std::vector<std::uint8_t>(kPongSize);
  void on(const lcm::ReceiveBuffer* rb, const std::string&) {
    std::memcpy(reply.data(), rb->data, 8);  // echo the sequence number
    lcm->publish("PONG", reply.data(), kPongSize);
  }
};

struct Ping {
  std::int64_t expect = -1, sent_ns = 0, rtt_ns = -1;
  void on(const lcm::ReceiveBuffer* rb, const std::string&) {
    std::int64_t seq;
    std::memcpy(&seq, rb->data, 8);
    if (seq == expect) rtt_ns = now_ns() - sent_ns;
  }
};
}  // namespace

int main(int argc, char** argv) {
  int count = 5000;
  double rate = 1000;
  bool want_rt = false;
  std::string url = "udpm://239.255.76.67:7667?ttl=0";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--count" && i + 1 < argc) count = std::atoi(argv[++i]);
    else if (a == "--rate-hz" && i + 1 < argc) rate = std::atof(argv[++i]);
    else if (a == "--lcm-url" && i + 1 < argc) url = argv[++i];
    else if (a == "--rt") want_rt = true;
    else {
      std::fprintf(stderr, "usage: lcm_pingpong [--count N] [--rate-hz R] [--lcm-url URL] [--rt]\n");
      return 2;
    }
  }
  const pid_t child = fork();
  if (child == 0) {
    if (want_rt) rt(1);
    lcm::LCM lcm(url);
    Pong pong{&lcm};
    lcm.subscribe("PING", &Pong::on, &pong);
    lcm.publish("PONG_READY", "", 0);
    while (getppid() != 1 && lcm.handleTimeout(200) >= 0) {
    }
    _exit(0);
  }
  if (want_rt) rt(0);
  lcm::LCM lcm(url);
  if (!lcm.good()) return 1;
  Ping ping;
  lcm.subscribe("PONG", &Ping::on, &ping);
  usleep(300000);  // the child subscribes
  std::vector<std::uint8_t> msg(kPingSize);
  std::vector<double> rtt;
  rtt.reserve(std::size_t(count));
  const auto period = std::int64_t(1e9 / rate);
  std::int64_t next = now_ns() + period;
  int lost = 0;
  for (std::int64_t k = 0; k < count; ++k) {
    const timespec ts{time_t(next / 1000000000), long(next % 1000000000)};
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
    ping.expect = k;
    ping.rtt_ns = -1;
    std::memcpy(msg.data(), &k, 8);
    ping.sent_ns = now_ns();  // before the send, as the bridge: the RTT includes it
    lcm.publish("PING", msg.data(), kPingSize);
    next += period;
    while (ping.rtt_ns < 0 && now_ns() < next) {
      pollfd p{lcm.getFileno(), POLLIN, 0};
      const std::int64_t left = next - now_ns();
      const timespec to{time_t(left / 1000000000), long(left % 1000000000)};
      if (ppoll(&p, 1, &to, nullptr) > 0) lcm.handle();
    }
    if (ping.rtt_ns < 0) ++lost;
    else rtt.push_back(double(ping.rtt_ns) * 1e-3);
  }
  kill(child, SIGTERM);
  waitpid(child, nullptr, 0);
  std::sort(rtt.begin(), rtt.end());
  auto pct = [&](double p) {
    if (rtt.empty()) return double(NAN);
    return rtt[std::min(rtt.size() - 1, std::size_t(std::ceil(p / 100 * double(rtt.size()))) - 1)];
  };
  std::printf("{\"count\": %zu, \"late\": %d, \"rtt_us\": {\"p50\": %.3f, \"p99\": %.3f, \"p999\": %.3f, \"max\": %.3f}}\n",
              rtt.size(), lost, pct(50), pct(99), pct(99.9), rtt.empty() ? NAN : rtt.back());
  return 0;
}
