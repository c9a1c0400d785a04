#include "haptics/rigsim/virtual_afm.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "physics/params/dynamics_params.hpp"

namespace telenano::rigsim {

namespace {

std::vector<std::string> make_names() {
  std::vector<std::string> n = {"Current (A)", "Bias (V)", "Z (m)", "Deflection (V)", "X (m)", "Y (m)"};
  for (int i = 1; n.size() < 24; ++i) n.push_back("Input " + std::to_string(i) + " (V)");
  for (int i = 1; n.size() < 128; ++i) n.push_back("Internal " + std::to_string(i) + " (V)");
  return n;
}

haptics::NanoSimulatorOptions sim_options(const physics::Params& p, const VirtualAfmOptions& o) {
  haptics::NanoSimulatorOptions s;
  s.contact_model = p.interaction.contact_model;
  s.initial_gap_m = o.gap_m;
  s.seed = o.seed;
  s.surface = o.surface.empty() ? nullptr : &o.surface;
  s.x0_m = o.x0_m, s.y0_m = o.y0_m;
  s.thermal_noise = true;
  return s;
}

}  // namespace

VirtualAfm::VirtualAfm(const physics::Params& params, VirtualAfmOptions options)
    : options_(std::move(options)),
      names_(make_names()),
      travel_m_(physics::piezo_stage_config(params).axes[2].range_m) {
  sim_ = std::make_unique<haptics::NanoSimulatorSlave>(params, sim_options(params, options_));
  z_ref_m_ = sim_->stage_position_m();
  x_ref_m_ = x_target_m_ = options_.x0_m;
  y_ref_m_ = y_target_m_ = options_.y0_m;
  thread_ = std::thread([this] { run(); });
}

VirtualAfm::~VirtualAfm() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

void VirtualAfm::run() {
  const auto period = std::chrono::duration<double>(options_.step_s);
  auto next = std::chrono::steady_clock::now();
  while (!stop_.load()) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      step(options_.step_s);
    }
    next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
    const auto now = std::chrono::steady_clock::now();
    if (next < now - 20 * period) next = now;  // after a stall, no catch-up burst
    std::this_thread::sleep_until(next);
  }
}

void VirtualAfm::step(double dt) {
  const haptics::SlaveSample s = sim_->read();
  if (withdrawing_) {
    z_ref_m_ = std::max(0.0, z_ref_m_ - withdraw_rate_m_per_s_ * dt);
    // Fully withdrawn once the stage, not only its reference, is at the top.
    if (z_ref_m_ <= 0.0 && s.z_m < 30e-9) withdrawing_ = false;
  } else if (controller_on_) {
    // Integral feedback on the deflection: toward the sample while it is below the setpoint.
    const double S = sim_->specs().S_m_per_V;
    z_ref_m_ = std::clamp(z_ref_m_ + 200.0 * (setpoint_V_ - s.deflection_V) * S * dt, 0.0, travel_m_);
  }
  // Follow Me: the lateral reference ramps to the target.
  const double v = custom_speed_ ? speed_m_per_s_ : scan_speed_m_per_s_;
  const double dx = x_target_m_ - x_ref_m_, dy = y_target_m_ - y_ref_m_, d = std::hypot(dx, dy);
  const double f = d > v * dt ? v * dt / d : 1.0;
  x_ref_m_ += f * dx, y_ref_m_ += f * dy;
  sim_->command_z(z_ref_m_);
  sim_->set_xy(x_ref_m_, y_ref_m_);
  sim_->advance(t_s_, dt);
  t_s_ += dt;
}

double VirtualAfm::signal(int index) {
  std::lock_guard<std::mutex> lock(mutex_);
  const haptics::SlaveSample s = sim_->read();
  switch (index) {
    case kZ: return 0.5 * travel_m_ - s.z_m;
    case kDeflection: return s.deflection_V;
    case kX: return s.x_m;
    case kY: return s.y_m;
    default: break;
  }
  return index >= 0 && index < 128 ? 0.0 : std::numeric_limits<double>::quiet_NaN();
}

bool VirtualAfm::z_controller_on() {
  std::lock_guard<std::mutex> lock(mutex_);
  return controller_on_;
}

void VirtualAfm::set_z_controller(bool on) {
  std::lock_guard<std::mutex> lock(mutex_);
  controller_on_ = on;
  if (on) withdrawing_ = false;
}

double VirtualAfm::z_m() {
  std::lock_guard<std::mutex> lock(mutex_);
  return 0.5 * travel_m_ - sim_->read().z_m;
}

bool VirtualAfm::set_z(double z_m) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (controller_on_) return false;
  withdrawing_ = false;
  z_ref_m_ = std::clamp(0.5 * travel_m_ - z_m, 0.0, travel_m_);
  return true;
}

void VirtualAfm::set_setpoint(double v) {
  std::lock_guard<std::mutex> lock(mutex_);
  setpoint_V_ = v;
}

double VirtualAfm::setpoint() {
  std::lock_guard<std::mutex> lock(mutex_);
  return setpoint_V_;
}

void VirtualAfm::withdraw() {
  std::lock_guard<std::mutex> lock(mutex_);
  controller_on_ = false;
  withdrawing_ = true;
}

bool VirtualAfm::withdrawing() {
  std::lock_guard<std::mutex> lock(mutex_);
  return withdrawing_;
}

int VirtualAfm::z_status() {
  std::lock_guard<std::mutex> lock(mutex_);
  return withdrawing_ ? 6 : controller_on_ ? 2 : 1;
}

void VirtualAfm::move_xy(double x, double y) {
  std::lock_guard<std::mutex> lock(mutex_);
  x_target_m_ = x, y_target_m_ = y;
}

bool VirtualAfm::moving() {
  std::lock_guard<std::mutex> lock(mutex_);
  return x_ref_m_ != x_target_m_ || y_ref_m_ != y_target_m_;
}

void VirtualAfm::stop_xy() {
  std::lock_guard<std::mutex> lock(mutex_);
  x_target_m_ = x_ref_m_, y_target_m_ = y_ref_m_;
}

std::pair<double, double> VirtualAfm::xy_m() {
  std::lock_guard<std::mutex> lock(mutex_);
  const haptics::SlaveSample s = sim_->read();
  return {s.x_m, s.y_m};
}

void VirtualAfm::set_speed(double v, bool custom) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (std::isfinite(v) && v > 0) speed_m_per_s_ = v;
  custom_speed_ = custom;
}

std::pair<double, bool> VirtualAfm::speed() {
  std::lock_guard<std::mutex> lock(mutex_);
  return {custom_speed_ ? speed_m_per_s_ : scan_speed_m_per_s_, custom_speed_};
}

std::vector<float> VirtualAfm::deflection_burst(double dt_s, std::size_t n) {
  std::vector<double> v;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    sim_->deflection_burst(1.0 / dt_s, n, v);
  }
  return std::vector<float>(v.begin(), v.end());
}

haptics::SlaveTruth VirtualAfm::truth() {
  std::lock_guard<std::mutex> lock(mutex_);
  return sim_->truth();
}

}  // namespace telenano::rigsim
