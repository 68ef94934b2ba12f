// libFuzzer harness: decode_message (bridge/src/lcm_interface.hpp) of every message
// type one node reads (lcm_messages.hpp; EHCTL_FUZZ_NODE picks the node). Arbitrary
// bytes must be refused or decode to a message that encodes back to the very same
// bytes (the decoder accepts exactly one message, no trailing or missing byte).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <tuple>
#include <vector>

#include "lcm_interface.hpp"
#include "lcm_messages.hpp"

namespace {

template <typename Message>
void check_one(const std::uint8_t* data, std::size_t size) {
  Message message{};
  if (!ehctl::bridge::decode_message(data, static_cast<int>(size), message)) return;
  const int encoded_size = message.getEncodedSize();
  if (encoded_size != static_cast<int>(size)) std::abort();
  std::vector<std::uint8_t> again(size);
  if (message.encode(again.data(), 0, encoded_size) != encoded_size) std::abort();
  if (std::memcmp(again.data(), data, size) != 0) std::abort();
}

template <typename... Messages>
void check_all(std::tuple<Messages...>*, const std::uint8_t* data, std::size_t size) {
  (check_one<Messages>(data, size), ...);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > (1u << 20)) return 0;  // an LCM datagram is far smaller
  check_all(static_cast<EHCTL_FUZZ_NODE*>(nullptr), data, size);
  return 0;
}
