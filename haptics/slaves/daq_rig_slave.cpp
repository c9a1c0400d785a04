#include "haptics/slaves/daq_rig_slave.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>

#include "physics/core/error.hpp"

namespace telenano::haptics {

namespace {

const char* const kAxis[3] = {"x", "y", "z"};

// One channel, its error naming the rig key of the part that is wrong.
void check(const DaqBoardInfo& board, const DaqChannel& c, DaqSubdeviceKind kind, const RigConfig& rig,
           const std::string& channel_key) {
  const ChannelCheck r = check_channel(board, c, kind);
  const bool output = kind == DaqSubdeviceKind::analog_output;
  const char* range_key = output ? "ao_range" : channel_key == "deflection_channel" ? "deflection_range" : "sensor_range";
  std::string key;
  int value = 0;
  switch (r.part) {
    case ChannelCheck::Part::ok: return;
    case ChannelCheck::Part::subdevice: key = output ? "ao_subdevice" : "ai_subdevice", value = c.subdevice; break;
    case ChannelCheck::Part::channel: key = channel_key, value = c.channel; break;
    case ChannelCheck::Part::range: key = range_key, value = c.range; break;
  }
  throw InputError(rig.origin + ": key '" + key + "' = " + std::to_string(value) + ": " + r.why);
}

}  // namespace

void check_rig_channels(const RigConfig& rig, const DaqBoardInfo& board) {
  if (rig.kind != RigKind::comedi) throw InputError(rig.origin + ": not a DAQ rig (its kind is not comedi)");
  for (int i = 0; i < 3; ++i) {
    check(board, rig.axes[i].reference, DaqSubdeviceKind::analog_output, rig, std::string(kAxis[i]) + "_reference_channel");
    check(board, rig.axes[i].sensor, DaqSubdeviceKind::analog_input, rig, std::string(kAxis[i]) + "_sensor_channel");
  }
  check(board, rig.deflection, DaqSubdeviceKind::analog_input, rig, "deflection_channel");
  if (rig.has_offset_channel) check(board, rig.offset, DaqSubdeviceKind::analog_output, rig, "offset_channel");
}

DaqRigSlave::DaqRigSlave(const RigConfig& rig, std::unique_ptr<Daq> daq, const DaqRigOptions& options)
    : rig_(rig),
      daq_(std::move(daq)),
      options_(options),
      guard_(rig.limits, rig.limits.travel_margin_m, rig.stage_travel_m - rig.limits.travel_margin_m) {
  const DaqBoardInfo& board = daq_->info();
  check_rig_channels(rig_, board);
  std::vector<DaqChannel> used;
  for (int i = 0; i < 3; ++i) {
    used.push_back(rig_.axes[i].reference);
    used.push_back(rig_.axes[i].sensor);
    inputs_[std::size_t(i)] = rig_.axes[i].sensor;
    std::snprintf(target_names_[i], sizeof(target_names_[i]), "ao%d.%d", rig_.axes[i].reference.subdevice,
                  rig_.axes[i].reference.channel);
  }
  used.push_back(rig_.deflection);
  inputs_[3] = rig_.deflection;
  if (rig_.has_offset_channel) {
    used.push_back(rig_.offset);
    std::snprintf(target_names_[3], sizeof(target_names_[3]), "ao%d.%d", rig_.offset.subdevice, rig_.offset.channel);
  }
  daq_->prepare(used);
  // A reading within two codes of a range's end is at its rail.
  for (std::size_t i = 0; i < 4; ++i) {
    const DaqRange& r = channel_range(board, inputs_[i]);
    const double lsb = channel_resolution_V(board, inputs_[i]);
    rail_low_V_[i] = r.min_V + 2 * lsb, rail_high_V_[i] = r.max_V - 2 * lsb;
  }

  specs_.name = "thesis DAQ rig (" + board.device + ", " + board.board + ")";
  specs_.z_min_m = guard_.z_min_m();
  specs_.z_max_m = guard_.z_max_m();
  specs_.position_resolution_m = std::abs(rig_.axes[2].sensor_m_per_V) * channel_resolution_V(board, rig_.axes[2].sensor);
  specs_.k_c_N_per_m = rig_.k_c_N_per_m;
  specs_.S_m_per_V = rig_.bridge.sensitivity_m_per_V;
  specs_.deflection_limit_V = rig_.bridge.amplifier_limit_V;
  specs_.force_resolution_N = rig_.k_c_N_per_m * rig_.bridge.sensitivity_m_per_V * channel_resolution_V(board, rig_.deflection);
  specs_.simulated = board.simulated;

  // Bumpless start: the references where the stage is; V_off out.
  if (rig_.has_offset_channel) write(rig_.offset, rig_.bridge.offset_V, target_names_[3]);
  read();
  if (sample_.fault) throw InputError(rig_.origin + ": " + board.device + ": " + guard_.message());
  x_start_m_ = sample_.x_m, y_start_m_ = sample_.y_m;
  guard_.start(sample_.z_m, options_.x0_m, options_.y0_m);
  sample_.x_m = options_.x0_m, sample_.y_m = options_.y0_m;
  write_z();
  write_xy();
}

DaqRigSlave::~DaqRigSlave() { close(); }

void DaqRigSlave::write(const DaqChannel& c, double volts, const char* what) noexcept {
  if (options_.dry_run) {
    options_.dry_run->record(what, volts, "V");
    return;
  }
  if (!daq_->write_V(c, volts)) guard_.latch(kSlaveFaultDevice, "a D/A write failed");
}

void DaqRigSlave::write_z() noexcept {
  write(rig_.axes[2].reference, guard_.z_reference_m() / rig_.axes[2].reference_m_per_V, target_names_[2]);
}

void DaqRigSlave::write_xy() noexcept {
  const double x = x_start_m_ + guard_.x_reference_m() - options_.x0_m;
  const double y = y_start_m_ + guard_.y_reference_m() - options_.y0_m;
  const double lo = rig_.limits.travel_margin_m, hi = rig_.stage_travel_m - rig_.limits.travel_margin_m;
  write(rig_.axes[0].reference, std::clamp(x, lo, hi) / rig_.axes[0].reference_m_per_V, target_names_[0]);
  write(rig_.axes[1].reference, std::clamp(y, lo, hi) / rig_.axes[1].reference_m_per_V, target_names_[1]);
}

SlaveSample DaqRigSlave::read() noexcept {
  double v[4];
  const auto t0 = std::chrono::steady_clock::now();
  if (!daq_->read_V(inputs_.data(), inputs_.size(), v)) guard_.latch(kSlaveFaultDevice, "an A/D read failed");
  // The read's duration: the board's own conversions on the simulated board,
  // the wall clock on a real one.
  reads_.add_ios(1);
  reads_.push(
      specs_.simulated ? double(inputs_.size()) * daq_->info().subdevices[std::size_t(inputs_[0].subdevice)].conversion_time_s
                       : std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  bool finite = true;
  for (std::size_t i = 0; i < 4; ++i) {
    finite = finite && std::isfinite(v[i]);
    if (std::isfinite(v[i]) && (v[i] <= rail_low_V_[i] || v[i] >= rail_high_V_[i]))
      guard_.latch(kSlaveFaultSaturation, i == 3 ? "the deflection input is at the rail of its A/D range"
                                                 : "an LVDT input is at the rail of its A/D range");
  }
  if (!finite) guard_.latch(kSlaveFaultNonFinite, "a NaN or Inf came from the A/D");
  // Eq. 3.2: zeta = S G2 (G1 V_out + V_off) = S (V + G2 V_off_software).
  const double V = v[3] + rig_.bridge.gain_2 * software_offset_V();
  const bool saturated = std::abs(v[3]) >= rig_.bridge.amplifier_limit_V * (1 - 1e-3);
  if (saturated) guard_.latch(kSlaveFaultSaturation, "the deflection amplifier saturated");
  sample_.z_m = rig_.axes[2].sensor_m_per_V * v[2];
  sample_.x_m = rig_.axes[0].sensor_m_per_V * v[0] - x_start_m_ + options_.x0_m;
  sample_.y_m = rig_.axes[1].sensor_m_per_V * v[1] - y_start_m_ + options_.y0_m;
  sample_.deflection_V = V;
  sample_.deflection_saturated = saturated;
  sample_.force_N = rig_.k_c_N_per_m * rig_.bridge.sensitivity_m_per_V * V;
  sample_.fault = guard_.faulted();
  return sample_;
}

void DaqRigSlave::command_z(double z_m) noexcept {
  if (guard_.faulted()) return;  // the retreat owns z
  guard_.next_z(z_m, dt_s_);
  write_z();
}

void DaqRigSlave::hold() noexcept {
  if (guard_.faulted()) return;
  write_z();  // the last safe reference, again
}

void DaqRigSlave::set_xy(double x_m, double y_m) noexcept {
  if (guard_.faulted()) return;
  guard_.next_xy(x_m, y_m, dt_s_);
  write_xy();
}

void DaqRigSlave::retreat() noexcept { guard_.latch(kSlaveFaultLoop, "the loop latched a fault and asked for the retreat"); }

void DaqRigSlave::advance(double, double dt_s) noexcept {
  dt_s_ = std::clamp(std::isfinite(dt_s) ? dt_s : 1e-3, 1e-6, 0.1);
  reads_.add_time(dt_s_);
  if (guard_.faulted() && !guard_.retreated()) {
    guard_.retreat_step(dt_s_);
    write_z();
  }
  daq_->advance(dt_s_);
}

double DaqRigSlave::deflection_burst(double rate_hz, std::size_t n, std::vector<double>& volts) {
  volts.assign(n, 0.0);
  daq_->read_burst(rig_.deflection, rate_hz, n, volts.data());
  for (double& v : volts) v += rig_.bridge.gain_2 * software_offset_V();
  return 1.0 / rate_hz;
}

SlaveStatus DaqRigSlave::status() const {
  SlaveStatus s;
  s.kind = "comedi";
  s.faults = guard_.faults();
  s.fault_message = guard_.message();
  s.retreated = guard_.retreated();
  if (guard_.has_soft_limit()) s.soft_limit_z_m = guard_.soft_limit_m();
  s.requests = reads_.ios();
  s.io_rate_hz = reads_.rate_hz();
  reads_.quantiles(s.latency_p50_s, s.latency_p99_s);
  return s;
}

SlaveTruth DaqRigSlave::truth() const noexcept {
  SlaveTruth t;
  const double threshold_N = rig_.approach.contact_threshold_V * rig_.k_c_N_per_m * rig_.bridge.sensitivity_m_per_V;
  t.contact = sample_.force_N > threshold_N;
  t.force_N = sample_.force_N;
  t.deflection_m = rig_.bridge.sensitivity_m_per_V * sample_.deflection_V;
  t.stage_z_m = sample_.z_m;
  t.tip_x_m = sample_.x_m, t.tip_y_m = sample_.y_m;
  if (guard_.has_soft_limit()) t.gap_m = guard_.soft_limit_m() - rig_.limits.beyond_contact_m - sample_.z_m;
  return t;
}

void DaqRigSlave::close() noexcept {
  if (closed_) return;
  closed_ = true;
  // Leave z retracted: the retreat ramp, 1 ms at a time (real time on a
  // board, simulated time on the simulated one), bounded to 10 s.
  guard_.latch(0, nullptr);
  const double dt = 1e-3;
  for (int i = 0; i < 10000 && !(guard_.retreated()); ++i) {
    guard_.retreat_step(dt);
    write_z();
    daq_->advance(dt);
    if (!specs_.simulated) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

}  // namespace telenano::haptics
