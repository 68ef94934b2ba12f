#pragma once
// An in-process LcmInterface for the allocation tests: a fixed ring of messages and a
// fixed table of subscriptions, so that the bus itself never allocates once built.
// publish() queues a copy; handle_until() dispatches the oldest message to every
// handler of its channel (handlers may publish: the copy is taken first).
#include <array>
#include <cstdint>
#include <cstring>
#include <string>

#include "lcm_interface.hpp"

namespace ehctl::bridge::test {

class FakeBus final : public LcmInterface {
 public:
  static constexpr int kSlots = 64, kBytes = 512, kSubscriptions = 16;

  void publish(const char* channel, const void* data, int size) override {
    if (drop_channel_ != nullptr && std::strcmp(channel, drop_channel_) == 0 &&
        ++seen_on_drop_channel_ == drop_nth_) {
      ++lost_;  // a datagram lost on the way
      return;
    }
    if (count_ == kSlots || size > kBytes) {
      ++dropped_;
      return;
    }
    Slot& s = slots_[static_cast<std::size_t>((head_ + count_) % kSlots)];
    s.channel = channel;
    s.size = size;
    std::memcpy(s.data, data, static_cast<std::size_t>(size));
    ++count_;
  }
  void subscribe(const std::string& channel, Handler handler) override {
    if (n_subscriptions_ < kSubscriptions)
      subscriptions_[static_cast<std::size_t>(n_subscriptions_++)] = {channel, std::move(handler)};
  }
  int handle_until(std::int64_t) override {
    if (count_ == 0) return 0;
    const Slot s = slots_[static_cast<std::size_t>(head_)];
    head_ = (head_ + 1) % kSlots;
    --count_;
    for (int i = 0; i < n_subscriptions_; ++i) {
      const auto& sub = subscriptions_[static_cast<std::size_t>(i)];
      if (sub.channel == s.channel) sub.handler(s.data, s.size);
    }
    return 1;
  }
  int dropped() const { return dropped_; }
  /// Lose the n-th message (from 1) published on `channel`.
  void lose(const char* channel, int n) {
    drop_channel_ = channel;
    drop_nth_ = n;
  }
  int lost() const { return lost_; }

 private:
  struct Slot {
    const char* channel = nullptr;
    int size = 0;
    std::uint8_t data[kBytes];
  };
  struct Subscription {
    std::string channel;
    Handler handler;
  };
  std::array<Slot, kSlots> slots_{};
  std::array<Subscription, kSubscriptions> subscriptions_{};
  int head_ = 0, count_ = 0, n_subscriptions_ = 0, dropped_ = 0;
  const char* drop_channel_ = nullptr;
  int drop_nth_ = 0, seen_on_drop_channel_ = 0, lost_ = 0;
};

}  // namespace ehctl::bridge::test
