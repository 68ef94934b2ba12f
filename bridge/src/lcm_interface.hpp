#pragma once
/// @file
/// LCM at the edge (as Drake's DrakeLcmInterface): the nodes talk to this interface
/// only. `Lcm` is the real implementation over lcm::LCM; with the URL "memq://" it is
/// an in-process queue for unit tests (nothing leaves the process). Channels are
/// C strings so that publishing in a tick loop builds no std::string (the bridge's
/// channel names are longer than the small-string buffer: each would be a malloc).
#include <lcm/lcm-cpp.hpp>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace ehctl::bridge {

class LcmInterface {
 public:
  using Handler = std::function<void(const void* data, int size)>;
  virtual ~LcmInterface() = default;
  virtual void publish(const char* channel, const void* data, int size) = 0;
  /// Raw bytes of every message on `channel`; decoding (and rejecting) is the node's.
  virtual void subscribe(const std::string& channel, Handler handler) = 0;
  /// Dispatch at most one pending message, waiting until the absolute CLOCK_MONOTONIC
  /// time `deadline_ns` at most. Returns 1 if a message was handled, 0 on timeout or
  /// signal, -1 on an error.
  virtual int handle_until(std::int64_t deadline_ns) = 0;
};

/// lcm::LCM behind the interface. Throws std::runtime_error if the URL cannot be used.
class Lcm final : public LcmInterface {
 public:
  explicit Lcm(const std::string& url);
  void publish(const char* channel, const void* data, int size) override;
  void subscribe(const std::string& channel, Handler handler) override;
  int handle_until(std::int64_t deadline_ns) override;
  const std::string& url() const { return url_; }

 private:
  struct Subscription {
    Handler handler;
    void on_message(const lcm::ReceiveBuffer* rbuf, const std::string&) {
      handler(rbuf->data, static_cast<int>(rbuf->data_size));
    }
  };
  std::string url_;
  lcm::LCM lcm_;
  std::vector<std::unique_ptr<Subscription>> subscriptions_;
};

/// Encode a generated LCM type into `buffer` (reused: no allocation once it is big
/// enough) and publish it.
template <typename Message>
void publish_message(LcmInterface& lcm, const char* channel, const Message& message,
                     std::vector<std::uint8_t>& buffer) {
  const int size = message.getEncodedSize();
  if (buffer.size() < static_cast<std::size_t>(size)) buffer.resize(static_cast<std::size_t>(size));
  message.encode(buffer.data(), 0, size);
  lcm.publish(channel, buffer.data(), size);
}

/// Decode exactly one message of type Message; false for garbage, a truncated
/// message, trailing bytes or another type's fingerprint.
template <typename Message>
bool decode_message(const void* data, int size, Message& message) {
  if (data == nullptr || size <= 0) return false;
  const int used = message.decode(data, 0, size);
  return used == size;
}

/// The controller's status (heartbeat), one channel for every plant; each plant's own
/// channels are in its descriptor (plant_descriptor.hpp).
inline constexpr const char* kControllerStatusChannel = "EHCTL_CONTROLLER_STATUS";
/// Multicast on loopback only: ttl=0 keeps every packet on this host.
inline constexpr const char* kDefaultLcmUrl = "udpm://239.255.76.67:7667?ttl=0";

}  // namespace ehctl::bridge
