// The per-message cost of the HIL bridge's authentication (bridge/src/message_auth.hpp):
// stamping, encoding and signing an EHB sensor message, and decoding and verifying it
// with its freshness check, against the same without a key. Four of these (sign and
// verify, each way) are what authentication adds to one round trip.
//   build/bridge/mac_bench
#include <benchmark/benchmark.h>

#include <vector>

#include "ehb_lcm.hpp"
#include "message_auth.hpp"

namespace {
using namespace ehctl::bridge;

class NullBus final : public LcmInterface {
 public:
  void publish(const char*, const void* data, int size) override {
    last.assign(static_cast<const std::uint8_t*>(data), static_cast<const std::uint8_t*>(data) + size);
  }
  void subscribe(const std::string&, Handler) override {}
  int handle_until(std::int64_t) override { return 0; }
  std::vector<std::uint8_t> last;
};

MessageAuth auth_of(bool enabled) {
  if (!enabled) return MessageAuth{};
  MessageAuth::Key key{};
  for (std::size_t i = 0; i < key.size(); ++i) key[i] = static_cast<std::uint8_t>(i);
  return MessageAuth(key);
}

void BM_SignAndPublish(benchmark::State& state) {
  const MessageAuth auth = auth_of(state.range(0) != 0);
  NullBus bus;
  bus.last.reserve(256);
  FreshnessSource freshness;
  std::vector<std::uint8_t> buffer(256);
  EhbSensorsMessage m{};
  m.circuit_count = 4;
  for (auto _ : state) {
    ++m.seq;
    publish_signed(bus, kEhbSensorsChannel, m, auth, freshness, buffer);
    benchmark::DoNotOptimize(bus.last.data());
  }
}
BENCHMARK(BM_SignAndPublish)->Arg(0)->Arg(1)->ArgName("authenticated");

void BM_ReceiveAndVerify(benchmark::State& state) {
  const MessageAuth auth = auth_of(state.range(0) != 0);
  NullBus bus;
  FreshnessSource freshness;
  std::vector<std::uint8_t> buffer(256);
  EhbSensorsMessage m{};
  m.circuit_count = 4;
  publish_signed(bus, kEhbSensorsChannel, m, auth, freshness, buffer);
  const std::vector<std::uint8_t> data = bus.last;
  for (auto _ : state) {
    FreshnessCheck check;  // a fresh receiver each time: the same message stays fresh
    EhbSensorsMessage out;
    const Verdict v =
        receive_signed(data.data(), int(data.size()), out, auth, check, m.freshness_ns);
    benchmark::DoNotOptimize(v);
  }
}
BENCHMARK(BM_ReceiveAndVerify)->Arg(0)->Arg(1)->ArgName("authenticated");
}  // namespace

BENCHMARK_MAIN();
