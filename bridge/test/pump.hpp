#pragma once
// In-process bus helpers for the node tests (memq://, FakeBus): hand every waiting
// message to its handlers, record what a node publishes, and publish numbered samples
// or commands the way the other node would.
#include <gtest/gtest.h>

#include <cstdint>
#include <initializer_list>
#include <limits>
#include <vector>

#include "lcm_interface.hpp"
#include "rt_util.hpp"

namespace ehctl::bridge::test {

/// Every waiting message to its handlers, including the ones those handlers publish,
/// until none is left.
inline void pump(LcmInterface& lcm) {
  while (lcm.handle_until(monotonic_ns()) > 0) {
  }
}

template <class Message>
void publish(LcmInterface& lcm, const char* channel, const Message& m) {
  std::vector<std::uint8_t> buf;
  publish_message(lcm, channel, m, buf);
}

/// Every `Message` published on `channel`, decoded, in order of arrival.
template <class Message>
struct Recorded {
  std::vector<Message> messages;
  Recorded(LcmInterface& lcm, const char* channel) {
    lcm.subscribe(channel, [this](const void* d, int n) {
      Message m;
      ASSERT_TRUE(decode_message(d, n, m));
      messages.push_back(m);
    });
  }
  Recorded(const Recorded&) = delete;  // the subscription holds `this`
  Recorded& operator=(const Recorded&) = delete;
};

/// Publishes messages numbered seq = 0, 1, 2, … (utime = seq ms), remembering for each
/// whether the receiver should refuse it.
template <class Message>
struct NumberedSender {
  LcmInterface& lcm;
  const char* channel;
  std::int64_t next_seq = 0;
  std::vector<bool> refused;
  std::vector<std::uint8_t> buf;

  NumberedSender(LcmInterface& bus, const char* on) : lcm(bus), channel(on) {}

  void send(Message m, bool refuse) {
    m.seq = next_seq;
    m.utime = next_seq * 1000;
    ++next_seq;
    publish_message(lcm, channel, m, buf);
    refused.push_back(refuse);
  }

  /// `good`, then for each of `fields` and each of NaN, +inf, −inf: `good` with that
  /// field so (to be refused) followed by `good` again.
  void send_non_finite_fields(const Message& good, std::initializer_list<double Message::*> fields) {
    send(good, false);
    for (double Message::*field : fields) {
      for (const double value : {std::numeric_limits<double>::quiet_NaN(),
                                 std::numeric_limits<double>::infinity(),
                                 -std::numeric_limits<double>::infinity()}) {
        Message m = good;
        m.*field = value;
        send(m, true);
        send(good, false);
      }
    }
  }
};

/// The controller's answer to sample `k`: a command whose `field` is `value`.
template <class Command, class Field>
void answer(LcmInterface& lcm, const char* channel, std::int64_t k, Field Command::*field,
            Field value) {
  Command c{};
  c.seq = k;
  c.utime = k * 1000;
  c.*field = value;
  publish(lcm, channel, c);
  pump(lcm);
}

/// A held-command plant node's watchdog, tick by tick: `first` is applied; the next
/// `watchdog_ticks` silent ticks hold it and the last of them trips the fail-safe, which
/// applies `safe`; an `invalid` command is refused (counted) and the fail-safe stays;
/// the next valid command, `resumed`, ends it. `answer(k, u)` sends the command of tick
/// k; `applied()` reads what the plant applies.
template <class Plant, class Answer, class Applied>
void expect_watchdog_cycle(Plant& plant, int watchdog_ticks, Answer answer, Applied applied,
                           double first, double safe, double invalid, double resumed) {
  std::int64_t k = 0;
  plant.publish_sample(k);
  answer(k, first);
  plant.finish_tick(k++);
  EXPECT_EQ(applied(), first);
  for (int silent = 1; silent <= watchdog_ticks; ++silent, ++k) {
    plant.publish_sample(k);
    plant.finish_tick(k);
    EXPECT_EQ(plant.fail_safe(), silent == watchdog_ticks) << silent;
    EXPECT_EQ(applied(), silent < watchdog_ticks ? first : safe) << silent;  // held, then safe
  }
  plant.publish_sample(k);
  answer(k, invalid);
  plant.finish_tick(k++);
  EXPECT_TRUE(plant.fail_safe());
  EXPECT_EQ(plant.stats().rejected.invalid, 1);
  plant.publish_sample(k);
  answer(k, resumed);
  plant.finish_tick(k);
  EXPECT_FALSE(plant.fail_safe());
  EXPECT_EQ(applied(), resumed);
}

}  // namespace ehctl::bridge::test
