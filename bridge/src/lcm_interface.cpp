#include "lcm_interface.hpp"

#include <poll.h>
#include <time.h>

#include <cerrno>
#include <stdexcept>

#include "rt_util.hpp"

namespace ehctl::bridge {
namespace {
constexpr int kQueueCapacity = 100000;
}

Lcm::Lcm(const std::string& url) : url_(url), lcm_(url) {
  if (!lcm_.good()) throw std::runtime_error("cannot open LCM URL '" + url + "'");
}

void Lcm::publish(const char* channel, const void* data, int size) {
  // The C API: lcm::LCM::publish takes a const std::string&.
  lcm_publish(lcm_.getUnderlyingLCM(), channel, data, static_cast<unsigned int>(size));
}

void Lcm::subscribe(const std::string& channel, Handler handler) {
  subscriptions_.push_back(std::make_unique<Subscription>(Subscription{std::move(handler)}));
  lcm::Subscription* sub =
      lcm_.subscribe(channel, &Subscription::on_message, subscriptions_.back().get());
  // LCM drops a message that finds its subscription's queue full (30 by default): a
  // flood of forged messages on a channel would push the real one out. Each is
  // rejected within microseconds, so a deep queue keeps up.
  if (sub != nullptr) sub->setQueueCapacity(kQueueCapacity);
}

int Lcm::handle_until(std::int64_t deadline_ns) {
  const int fd = lcm_.getFileno();
  std::int64_t remaining = deadline_ns - monotonic_ns();
  if (remaining < 0) remaining = 0;
  timespec timeout{static_cast<time_t>(remaining / 1000000000),
                   static_cast<long>(remaining % 1000000000)};
  pollfd p{fd, POLLIN, 0};
  const int ready = ppoll(&p, 1, &timeout, nullptr);
  if (ready < 0) return errno == EINTR ? 0 : -1;
  if (ready == 0) return 0;
  return lcm_.handle() == 0 ? 1 : -1;
}

}  // namespace ehctl::bridge
