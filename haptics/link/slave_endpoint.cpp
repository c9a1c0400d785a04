#include "haptics/link/slave_endpoint.hpp"

#include <algorithm>
#include <cmath>

namespace telenano::link {

const char* link_fault_name(std::size_t bit_index) {
  static const char* const names[kLinkFaultKinds] = {"link_dead", "non_finite", "deflection_saturation", "ended",
                                                           "device"};
  return bit_index < kLinkFaultKinds ? names[bit_index] : "?";
}

namespace {
haptics::SafetyConfig safety_config(const SlaveSafetySettings& s) {
  haptics::SafetyConfig c;
  c.slave_force_limit_N = s.force_limit_N;
  return c;
}
}  // namespace

SlaveEndpoint::SlaveEndpoint(haptics::SlaveDevice& device, const SchemeParams& params, const SlaveSafetySettings& s)
    : device_(device),
      params_(params),
      settings_(s),
      half_(make_slave_half(params, device.specs(), s.force_limit_N)),
      safety_(safety_config(s)) {}

void SlaveEndpoint::begin(double t_s) noexcept {
  const haptics::SlaveSample s = device_.read();
  half_->begin(s);
  z_reference_m_ = z_start_m_ = s.z_m;
  stage_start_m_ = device_.truth().stage_z_m;
  faults_ = 0;
  retreat_asked_ = false;
  safety_.reset();
  live_ = true;
  heard_ = false;
  last_rx_s_ = t_s;
  echo_s_ = -1;
  stats_ = {};
}

void SlaveEndpoint::receive(const Received& r, double t_s) noexcept {
  if (!live_) return;
  last_rx_s_ = t_s;
  heard_ = true;
  echo_s_ = r.header.t_send_s, echo_rx_s_ = t_s;
  if (r.header.t_echo_s >= 0) {
    stats_.rtt_s = t_s - r.header.t_echo_s - r.header.hold_s;
    stats_.max_rtt_s = std::max(stats_.max_rtt_s, stats_.rtt_s);
  }
  if (r.header.type != DatagramType::master_stream) return;
  ++stats_.master_datagrams;
  master_ = r.master;
  if (!faults_) half_->receive(r.master);
}

void SlaveEndpoint::latch(std::uint32_t bits) noexcept {
  if (!faults_) {
    fault_z_m_ = std::isfinite(z_reference_m_) ? z_reference_m_ : device_.read().z_m;
    fault_t_s_ = -1;  // set by the next tick
  }
  faults_ |= bits;
}

void SlaveEndpoint::reset_faults() noexcept {
  if (!live_ || (faults_ & (kLinkFaultDead | kLinkFaultEnded))) return;
  faults_ = 0;
  safety_.reset();
  half_->begin(device_.read());
}

void SlaveEndpoint::tick(double t_s, double dt_s, SlaveStream& out, DatagramHeader& header) noexcept {
  out = SlaveStream{};
  const haptics::SlaveSample s = device_.read();
  const haptics::SlaveSpecs& specs = device_.specs();
  safety_.begin_tick();
  if (!std::isfinite(s.z_m) || !std::isfinite(s.force_N) || !std::isfinite(s.deflection_V)) latch(kLinkFaultNonFinite);
  // A rig that latched a fault of its own (a lost controller, a railed
  // input) is retreating by its rules: the session retreats with it, and
  // the master hears it in every stream that follows.
  // (Not the rig's answer to a retreat this end asked for.)
  if (s.fault && !retreat_asked_) latch(kLinkFaultDevice);
  const double silence_s = heard_ ? settings_.dead_heartbeats * settings_.heartbeat_s : settings_.first_datagram_s;
  if (live_ && t_s - last_rx_s_ > silence_s) latch(kLinkFaultDead);
  if (!live_ && !faults_) latch(kLinkFaultEnded);  // no session: keep the tip away

  double z = z_reference_m_;
  if (faults_) {
    // Retreat: hold where the fault found the stage, then ramp away from the sample.
    // A rig slave also gets its own retreat (latched, at the rig file's
    // distance and speed, docs/rig.md "Safety"): it then owns z, whatever
    // the reference; the simulator's is a hold the reference overrides.
    if (fault_t_s_ < 0) fault_t_s_ = t_s, stats_.retreat_started_s = t_s, retreat_asked_ = true, device_.retreat();
    const double moving = std::max(0.0, t_s - fault_t_s_ - settings_.retreat_hold_s);
    z = fault_z_m_ - std::min(settings_.retreat_distance_m, settings_.retreat_speed_m_per_s * moving);
    out.flags |= kSlaveFlagRetreating;
  } else {
    z = half_->step(s, dt_s, out);
    if (!std::isfinite(z)) {
      latch(kLinkFaultNonFinite);
      z = fault_z_m_;
    } else {
      // The force limit on the measured force: no deeper than where the
      // cantilever's stiffness would take the force to the limit less the
      // reading's noise (its peak-to-peak, force_resolution_N: the true
      // force may be that far above the reading), counted from the lower
      // of the stage's reading and the last reference (the reading is
      // noisy, the reference may lead a lagging stage), and back off while
      // above the limit (SafetyMonitor); a saturated deflection stops the
      // approach. A limit beyond the deflection's range is the range's end
      // (a saturated reading cannot show how far past it the force went).
      // Each tick goes at most half the way to that depth: a jump of the
      // whole way (a delayed command can ask for hundreds of nm in one
      // tick) rings the stage (450 Hz) and its overshoot pressed the tip
      // past the limit; halving converges on it in a few ticks.
      const double k_c = specs.k_c_N_per_m;
      const double range_N = specs.deflection_limit_V * k_c * specs.S_m_per_V;
      const double limit_N = range_N > 0 ? std::min(settings_.force_limit_N, range_N) : settings_.force_limit_N;
      const double headroom_N = limit_N - specs.force_resolution_N - s.force_N;
      const double from_m = std::min(s.z_m, z_reference_m_);
      if (k_c > 0) z = std::min(z, from_m + 0.5 * std::max(0.0, headroom_N) / k_c);
      z = safety_.limit_slave(z, s.z_m, s.force_N, s.deflection_saturated, k_c);
      if (safety_.tick_faults() & haptics::kFaultSlaveForceLimit) out.flags |= kSlaveFlagForceLimit;
      if (safety_.latched() & haptics::kFaultDeflectionSaturated) latch(kLinkFaultDeflection);
      if (master_.flags & kMasterFlagXY) x_m_ = master_.x_m, y_m_ = master_.y_m, device_.set_xy(x_m_, y_m_);
    }
  }
  if (specs.z_max_m > specs.z_min_m) z = std::clamp(z, specs.z_min_m, specs.z_max_m);
  if (!faults_) half_->applied(z);
  if (s.force_N > settings_.force_limit_N) ++stats_.force_limit_ticks;
  z_reference_m_ = z;
  device_.command_z(z);
  device_.advance(t_s, dt_s);
  safety_.end_tick();

  // What goes back: the reading after this tick, the truth where known.
  const haptics::SlaveSample after = device_.read();
  const haptics::SlaveTruth truth = device_.truth();
  out.z_m = after.z_m;
  out.x_m = after.x_m, out.y_m = after.y_m;
  out.deflection_V = after.deflection_V;
  out.force_N = after.force_N;
  out.z_target_m = z;
  out.gap_m = truth.gap_m;
  out.surface_height_m = truth.surface_height_m;
  out.tip_x_m = truth.tip_x_m;
  out.tip_y_m = truth.tip_y_m;
  out.stage_z_m = truth.stage_z_m;
  if (after.deflection_saturated) out.flags |= kSlaveFlagSaturated;
  if (truth.contact) out.flags |= kSlaveFlagContact;
  out.faults = faults_;
  ++stats_.ticks;
  if (std::isfinite(after.force_N)) stats_.max_force_N = std::max(stats_.max_force_N, after.force_N);
  out_ = out;

  header = DatagramHeader{};
  header.type = DatagramType::slave_stream;
  header.t_send_s = t_s;
  header.t_echo_s = echo_s_;
  header.hold_s = echo_s_ >= 0 ? t_s - echo_rx_s_ : 0.0;
}

ObserverFrame SlaveEndpoint::frame(double t_s) const noexcept {
  ObserverFrame f;
  f.t_s = t_s;
  f.master_x_m = master_.master_x_m;
  f.master_F_N = master_.master_F_N;
  f.felt_F_N = master_.felt_F_N;
  f.z_m = out_.z_m;
  f.z_target_m = out_.z_target_m;
  f.force_N = out_.force_N;
  f.deflection_V = out_.deflection_V;
  f.gap_m = out_.gap_m;
  f.surface_height_m = out_.surface_height_m;
  f.tip_x_m = out_.tip_x_m;
  f.tip_y_m = out_.tip_y_m;
  f.rtt_s = stats_.rtt_s;
  f.alpha_p = params_.alpha_p;
  f.alpha_f = params_.alpha_f;
  f.ticks = stats_.ticks;
  f.faults = out_.faults;
  f.flags = out_.flags;
  f.scheme = static_cast<std::uint8_t>(params_.scheme);
  f.master_connected = live_ && !(faults_ & (kLinkFaultDead | kLinkFaultEnded)) ? 1 : 0;
  return f;
}

haptics::TeleopRecord SlaveEndpoint::record(double t_s) const noexcept {
  haptics::TeleopRecord r{};
  r.t_s = t_s;
  r.master_x_m = r.master_x_ref_m = master_.master_x_m;
  r.master_F_N = master_.master_F_N;
  r.slave_x_m = out_.z_m - z_start_m_;
  r.slave_F_N = out_.force_N;
  r.alpha_p_master_x_m = params_.alpha_p * master_.master_x_m;
  r.alpha_f_slave_F_N = params_.alpha_f * out_.force_N;
  r.fault = faults_;
  r.gap_m = out_.gap_m;
  r.deflection_V = out_.deflection_V;
  r.surface_height_m = out_.surface_height_m;
  r.tip_x_m = out_.tip_x_m;
  r.tip_y_m = out_.tip_y_m;
  r.stage_z_m = out_.stage_z_m - stage_start_m_;
  r.contact = (out_.flags & kSlaveFlagContact) != 0;
  r.link_delay_s = std::max(0.0, stats_.rtt_s) / 2 + (t_s - last_rx_s_);
  return r;
}

}  // namespace telenano::link
