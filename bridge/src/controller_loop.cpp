#include "controller_loop.hpp"

namespace ehctl::bridge {

ControllerLoop::ControllerLoop(LcmInterface& lcm, const MessageAuth& auth)
    : lcm_(lcm), auth_(auth) {
  compute_ns_.reserve(1 << 20);
  interval_ns_.reserve(1 << 20);
  delivery_ns_.reserve(1 << 20);
  buffer_.resize(256);
  command_buffer_.resize(256);
}

void ControllerLoop::resend_command(const char* command_channel) {
  restamp(command_buffer_.data(), command_size_, auth_, freshness_);
  lcm_.publish(command_channel, command_buffer_.data(), command_size_);
  ++commands_resent_;
}

bool ControllerLoop::admit_sample(std::int64_t seq, std::int64_t utime,
                                  std::int64_t received_ns) {
  if (const Verdict v = sequence_.check(seq); v != Verdict::kAccept) {
    rejected_.count(v);
    sequence_.reject(seq);
    return false;
  }
  if (sequence_.last() >= 0 && seq > sequence_.last()) {  // not across a resync
    missed_samples_ += seq - sequence_.last() - 1;
    if (interval_ns_.size() < interval_ns_.capacity())
      interval_ns_.push_back(double(received_ns - last_received_ns_));
  }
  last_received_ns_ = received_ns;
  sequence_.accept(seq);
  last_utime_ = utime;
  return true;
}

void ControllerLoop::command_sent(bool fault, std::int32_t compute_ns) {
  ++commands_sent_;
  last_fault_ = fault;
  if (fault) ++fault_count_;
  compute_last_ns_ = compute_ns;
  if (compute_last_ns_ > compute_max_ns_) compute_max_ns_ = compute_last_ns_;
  compute_sum_ns_ += double(compute_last_ns_);
  if (compute_ns_.size() < compute_ns_.capacity()) compute_ns_.push_back(double(compute_last_ns_));
  if (commands_sent_ % 100 == 0) publish_status();
}

void ControllerLoop::publish_status() {
  auto& s = status_;
  s.utime = last_utime_;
  s.seq = sequence_.last();
  s.fault = last_fault_;
  s.fault_count = fault_count_;
  s.commands_sent = commands_sent_;
  s.missed_samples = missed_samples_;
  s.rejected_garbage = rejected_.garbage;
  s.rejected_unauthenticated = rejected_.unauthenticated;
  s.rejected_replayed = rejected_.replayed;
  s.rejected_duplicate = rejected_.duplicate;
  s.rejected_out_of_order = rejected_.stale + rejected_.out_of_order;
  s.compute_time_ns_last = compute_last_ns_;
  s.compute_time_ns_max = compute_max_ns_;
  s.compute_time_ns_mean = commands_sent_ ? compute_sum_ns_ / double(commands_sent_) : 0.0;
  publish_signed(lcm_, kControllerStatusChannel, s, auth_, freshness_, buffer_);
}

}  // namespace ehctl::bridge
