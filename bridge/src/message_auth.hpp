#pragma once
/// @file
/// Authenticated LCM messages, the idea of AUTOSAR SecOC: every message carries a
/// freshness value (`freshness_ns`, message_gate.hpp) and a MAC (`mac`, its last field:
/// the last kMacBytes bytes of the encoding), HMAC-SHA-256 (libsodium) over every byte
/// before it, truncated to 128 bits. Each `ehctl hil` run draws a new 256-bit key and
/// hands it to the two nodes in a file only its owner can read (read_key_file).
///
/// Receivers decode, then verify the MAC, then check freshness, and only then apply the
/// gates of message_gate.hpp: a forged or replayed message is counted and dropped and
/// moves no sequence or slot. A disabled MessageAuth (`--no-auth`) signs nothing and
/// checks nothing (for the benchmark's unauthenticated baseline and hand-run nodes).
#include <sodium.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "lcm_interface.hpp"
#include "message_gate.hpp"
#include "rt_util.hpp"

namespace ehctl::bridge {

class MessageAuth {
 public:
  static constexpr int kKeyBytes = 32;
  static constexpr int kMacBytes = 16;
  using Key = std::array<std::uint8_t, kKeyBytes>;

  /// Disabled: no MAC written, none checked.
  MessageAuth() = default;
  /// Throws std::runtime_error if libsodium cannot initialise.
  explicit MessageAuth(const Key& key);

  bool enabled() const { return enabled_; }
  /// Write the MAC of data[0, size - kMacBytes) into its last kMacBytes bytes.
  void sign(std::uint8_t* data, int size) const;
  /// The MAC in the last kMacBytes bytes matches (constant time).
  bool verify(const std::uint8_t* data, int size) const;

 private:
  void mac(const std::uint8_t* data, int size, std::uint8_t out[crypto_auth_hmacsha256_BYTES]) const;

  crypto_auth_hmacsha256_state keyed_{};  ///< HMAC state after the key: copied per message
  bool enabled_ = false;
};

/// The run's key from `path`: exactly kKeyBytes bytes in a regular file owned by this
/// user that neither group nor others may read. Throws cli::InputError naming the file
/// and the rule it breaks.
MessageAuth::Key read_key_file(const std::string& path);

/// Stamp `message` with the next freshness value, encode it into `buffer` (reused),
/// sign it and publish it.
template <typename Message>
void publish_signed(LcmInterface& lcm, const char* channel, Message& message,
                    const MessageAuth& auth, FreshnessSource& freshness,
                    std::vector<std::uint8_t>& buffer) {
  message.freshness_ns = freshness.next(monotonic_ns());
  const int size = message.getEncodedSize();
  if (buffer.size() < static_cast<std::size_t>(size)) buffer.resize(static_cast<std::size_t>(size));
  message.encode(buffer.data(), 0, size);
  if (auth.enabled()) auth.sign(buffer.data(), size);
  lcm.publish(channel, buffer.data(), size);
}

/// An encoded message `data` sent again: the next freshness value written into its
/// `freshness_ns` field (the 8 big-endian bytes before the MAC, in every type) and signed
/// again; the content is unchanged.
inline void restamp(std::uint8_t* data, int size, const MessageAuth& auth,
                    FreshnessSource& freshness) {
  if (size < MessageAuth::kMacBytes + 8) return;
  const auto value = static_cast<std::uint64_t>(freshness.next(monotonic_ns()));
  std::uint8_t* field = data + size - MessageAuth::kMacBytes - 8;
  for (int i = 0; i < 8; ++i) field[i] = static_cast<std::uint8_t>(value >> (56 - 8 * i));
  if (auth.enabled()) auth.sign(data, size);
}

/// Decode one received message and, when `auth` is enabled, check its MAC and then its
/// freshness (accepting the freshness value of an authentic, fresh message).
template <typename Message>
Verdict receive_signed(const void* data, int size, Message& message, const MessageAuth& auth,
                       FreshnessCheck& freshness, std::int64_t now_ns) {
  if (!decode_message(data, size, message)) return Verdict::kGarbage;
  if (!auth.enabled()) return Verdict::kAccept;
  if (!auth.verify(static_cast<const std::uint8_t*>(data), size)) return Verdict::kUnauthenticated;
  if (!freshness.fresh(message.freshness_ns, now_ns)) return Verdict::kReplayed;
  freshness.accept(message.freshness_ns);
  return Verdict::kAccept;
}

}  // namespace ehctl::bridge
