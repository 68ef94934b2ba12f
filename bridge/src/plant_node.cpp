#include "plant_node.hpp"

#include <cmath>
#include <cstdio>

#include "rt_util.hpp"

namespace ehctl::bridge {
namespace {
constexpr std::int64_t kStatusEveryTicks = 10;
}

PlantNode::PlantNode(LcmInterface& lcm, const PlantNodeOptions& options)
    : lcm_(lcm),
      options_(options),
      plant_(sim::make_ehb_plant(options.scenario)),
      state_(plant_.initial_state()),
      sensors_(options.scenario.sensors, options.scenario.seed),
      scoring_(options.scenario.scenario),
      watchdog_(options.watchdog_ticks) {
  scenario_ticks_ = static_cast<std::int64_t>(
      std::llround(sim::ehb_scenario_duration(options.scenario.scenario) / sim::kEhbTick));
  const double duration = options.duration_s > 0
                              ? options.duration_s
                              : sim::ehb_scenario_duration(options.scenario.scenario);
  stats_.ticks = static_cast<std::int64_t>(std::llround(duration / sim::kEhbTick));
  stats_.rtt_us.reserve(static_cast<std::size_t>(stats_.ticks));
  stats_.jitter_us.reserve(static_cast<std::size_t>(stats_.ticks));
  buffer_.resize(256);
  lcm_.subscribe(kCommandChannel, [this](const void* d, int n) { on_command(d, n); });
  lcm_.subscribe(kControllerStatusChannel,
                 [this](const void* d, int n) { on_controller_status(d, n); });
}

void PlantNode::on_command(const void* data, int size) {
  const std::int64_t received_ns = monotonic_ns();
  ehctl_lcm::lcmt_ehctl_actuator_command cmd;
  if (!decode_message(data, size, cmd)) {
    stats_.rejected.count(Verdict::kGarbage);
    return;
  }
  Verdict v = slot_.check(cmd.seq, cmd.utime);
  if (v == Verdict::kAccept &&
      !(std::isfinite(cmd.motor_torque_nm) && std::isfinite(cmd.pressure_desired_pa)))
    v = Verdict::kInvalid;
  if (v != Verdict::kAccept) {
    stats_.rejected.count(v);
    return;
  }
  slot_.accept();
  controller_seen_ = true;
  torque_ = cmd.motor_torque_nm;
  p_des_ = cmd.pressure_desired_pa;
  have_command_ = true;
  last_rtt_us_ = double(received_ns - publish_ns_) * 1e-3;
  stats_.rtt_us.push_back(last_rtt_us_);
}

// Sample at t_k and send seq k (as `ehctl sim`: reference, then the DAQ sample).
void PlantNode::publish_sample(std::int64_t k) {
  // Runs longer than the scenario repeat its reference.
  const std::int64_t k_ref = scenario_ticks_ > 0 ? k % scenario_ticks_ : k;
  t_sample_ = double(k_ref) * sim::kEhbTick;
  reference_ = sim::ehb_reference(options_.scenario.scenario, t_sample_);
  p_true_at_sample_ = state_.master_pressure;
  const auto m = sensors_.sample(state_, reference_.pedal_stroke_m,
                                 options_.scenario.plant.circuit_count);
  ehctl_lcm::lcmt_ehctl_sensors msg{};
  msg.utime = static_cast<std::int64_t>(std::llround(double(k) * sim::kEhbTick * 1e6));
  msg.seq = k;
  msg.request_source = reference_.pedal ? 1 : 0;
  msg.pressure_request_pa = reference_.pressure_request_pa;
  msg.pedal_angle_rad = m.pedal_angle;
  msg.encoder_counts = m.encoder_counts;
  msg.master_pressure_pa = m.master_pressure;
  msg.circuit_count = static_cast<std::int8_t>(options_.scenario.plant.circuit_count);
  for (int i = 0; i < 4; ++i) msg.wheel_pressure_pa[i] = m.wheel_pressure[i];
  slot_.expect(k, msg.utime);
  publish_ns_ = monotonic_ns();  // before the send: the round trip includes it
  publish_message(lcm_, kSensorsChannel, msg, buffer_);
}

// Apply tick k's command (or hold the last one; backup once the watchdog trips)
// over [t_k, t_k+1).
void PlantNode::finish_tick(std::int64_t k) {
  const bool fresh = slot_.received();
  if (!fresh) ++stats_.deadline_misses;
  if (fresh) ++stats_.commands_applied;
  if (watchdog_.tick(fresh)) {
    plant_.set_mode(state_, watchdog_.tripped() ? plant::EhbMode::kBackup : plant::EhbMode::kActive);
    if (watchdog_.tripped()) {
      torque_ = 0;  // fail-safe: motor off, the driver brakes through the backup path
      have_command_ = false;
    }
    publish_status(k);
  }
  if (fresh && k < scenario_ticks_) scoring_.add(t_sample_, p_des_, p_true_at_sample_);

  plant::EhbInput<double> u;
  u.motor_torque = watchdog_.tripped() ? 0.0 : torque_;
  u.push_rod_stroke = sim::ehb_push_rod_stroke(reference_.pedal_stroke_m);
  plant_.step(state_, u, sim::kEhbTick);
  if (k % kStatusEveryTicks == 0) publish_status(k);
}

void PlantNode::publish_status(std::int64_t k) {
  ehctl_lcm::lcmt_ehctl_plant_status s{};
  s.utime = static_cast<std::int64_t>(std::llround(double(k) * sim::kEhbTick * 1e6));
  s.seq = k;
  s.mode = static_cast<std::int8_t>(state_.mode);
  s.watchdog_tripped = watchdog_.tripped();
  s.ticks_since_command = watchdog_.ticks_since_command();
  s.watchdog_trips = watchdog_.trips();
  s.commands_applied = stats_.commands_applied;
  s.rejected_garbage = stats_.rejected.garbage;
  s.rejected_stale = stats_.rejected.stale;
  s.rejected_duplicate = stats_.rejected.duplicate;
  s.rejected_out_of_order = stats_.rejected.out_of_order;
  s.rejected_invalid = stats_.rejected.invalid;
  s.deadline_misses = stats_.deadline_misses;
  s.master_pressure_pa = state_.master_pressure;
  s.last_rtt_us = last_rtt_us_;
  publish_message(lcm_, kPlantStatusChannel, s, buffer_);
}

bool PlantNode::wait_for_controller(std::string& error) {
  if (options_.wait_controller_s <= 0) return true;
  const std::int64_t give_up =
      monotonic_ns() + static_cast<std::int64_t>(options_.wait_controller_s * 1e9);
  while (!controller_seen_ && !stop_requested()) {
    if (monotonic_ns() >= give_up) {
      error = "no controller status on " + std::string(kControllerStatusChannel) + " within " +
              std::to_string(options_.wait_controller_s) + " s";
      return false;
    }
    lcm_.handle_until(std::min(give_up, monotonic_ns() + 50000000));
  }
  return true;
}

bool PlantNode::run(std::string& error) {
  if (!wait_for_controller(error)) return false;
  const bool realtime = options_.mode == TimingMode::kRealtime;
  const auto period_ns = static_cast<std::int64_t>(std::llround(1e9 / options_.rate_hz));
  const auto lockstep_timeout_ns = static_cast<std::int64_t>(options_.lockstep_timeout_s * 1e9);
  const std::int64_t progress_every = std::max<std::int64_t>(1, stats_.ticks / 10);
  const auto spin_ns = static_cast<std::int64_t>(options_.spin_us * 1e3);
  const std::int64_t start_ns = monotonic_ns() + 2 * period_ns;
  if (realtime) sleep_until_spinning(start_ns, spin_ns);

  for (std::int64_t k = 0; k < stats_.ticks; ++k) {
    if (stop_requested()) {
      stats_.interrupted = true;
      stats_.ticks = k;
      break;
    }
    const std::int64_t deadline = start_ns + (k + 1) * period_ns;
    const bool late_start = realtime && monotonic_ns() - (deadline - period_ns) > period_ns / 2;
    const std::int64_t misses_before = stats_.deadline_misses;
    publish_sample(k);
    if (realtime) {
      // Handle messages until the command of tick k is in, then sleep to the next
      // deadline on the absolute clock; the plant steps in the slack.
      while (!slot_.received() && monotonic_ns() < deadline && !stop_requested())
        lcm_.handle_until(deadline);
      while (lcm_.handle_until(0) > 0) {
      }  // drain what else is queued (late duplicates, injected traffic)
      finish_tick(k);
      if (late_start && stats_.deadline_misses > misses_before) ++stats_.misses_late_start;
      if (monotonic_ns() > deadline) ++stats_.overruns;
      sleep_until_spinning(deadline, spin_ns);
      stats_.jitter_us.push_back(double(monotonic_ns() - deadline) * 1e-3);
    } else {
      const std::int64_t give_up = monotonic_ns() + lockstep_timeout_ns;
      while (!slot_.received() && monotonic_ns() < give_up && !stop_requested())
        lcm_.handle_until(give_up);
      finish_tick(k);
    }
    if (options_.progress && (k + 1) % progress_every == 0) {
      std::fprintf(stderr, "[plant] tick %lld/%lld  mode %s  misses %lld  rejected %lld\n",
                   static_cast<long long>(k + 1), static_cast<long long>(stats_.ticks),
                   plant::to_string(state_.mode), static_cast<long long>(stats_.deadline_misses),
                   static_cast<long long>(stats_.rejected.total()));
    }
  }
  publish_status(stats_.ticks);
  stats_.watchdog_trips = watchdog_.trips();
  stats_.final_mode = state_.mode;
  stats_.metrics = scoring_.metrics();
  return true;
}

}  // namespace ehctl::bridge
