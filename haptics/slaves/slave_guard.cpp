#include "haptics/slaves/slave_guard.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace telenano::haptics {

SlaveGuard::SlaveGuard(const SlaveSafetyLimits& limits, double z_min_m, double z_max_m)
    : limits_(limits), z_min_m_(z_min_m), z_max_m_(z_max_m), soft_limit_m_(z_max_m) {}

void SlaveGuard::set_range(double z_min_m, double z_max_m) noexcept {
  z_min_m_ = z_min_m, z_max_m_ = z_max_m;
  soft_limit_m_ = has_soft_limit_ ? std::clamp(soft_limit_m_, z_min_m, z_max_m) : z_max_m;
}

void SlaveGuard::start(double z_m, double x_m, double y_m) noexcept {
  z_ = std::clamp(std::isfinite(z_m) ? z_m : z_min_m_, z_min_m_, z_max_m_);
  x_ = std::isfinite(x_m) ? x_m : 0.0;
  y_ = std::isfinite(y_m) ? y_m : 0.0;
}

double SlaveGuard::next_z(double z_m, double dt_s) noexcept {
  if (faulted() || !std::isfinite(z_m)) return z_;
  const double target = std::clamp(z_m, z_min_m_, std::min(z_max_m_, soft_limit_m_));
  const double step = limits_.z_slew_m_per_s * std::max(0.0, dt_s);
  z_ = std::clamp(target, z_ - step, z_ + step);
  return z_;
}

void SlaveGuard::next_xy(double& x_m, double& y_m, double dt_s) noexcept {
  if (faulted() || !std::isfinite(x_m) || !std::isfinite(y_m)) {
    x_m = x_, y_m = y_;
    return;
  }
  // Slew along the straight line (Fig. 3.17: the xy path stays straight).
  const double dx = x_m - x_, dy = y_m - y_, d = std::hypot(dx, dy);
  const double step = limits_.xy_slew_m_per_s * std::max(0.0, dt_s);
  const double f = d > step ? step / d : 1.0;
  x_ += f * dx, y_ += f * dy;
  x_m = x_, y_m = y_;
}

void SlaveGuard::set_soft_limit(double z_max_m) noexcept {
  if (!std::isfinite(z_max_m)) return;
  soft_limit_m_ = std::clamp(z_max_m, z_min_m_, z_max_m_);
  has_soft_limit_ = true;
}

void SlaveGuard::latch(std::uint32_t bits, const char* message) noexcept {
  faults_.fetch_or(bits, std::memory_order_acq_rel);
  bool expected = false;
  if (message && message_taken_.compare_exchange_strong(expected, true)) {
    std::strncpy(message_, message, sizeof(message_) - 1);
    message_ready_.store(true, std::memory_order_release);
  }
}

const char* SlaveGuard::message() const noexcept {
  return message_ready_.load(std::memory_order_acquire) ? message_ : "";
}

double SlaveGuard::retreat_step(double dt_s) noexcept {
  if (!retreat_started_) {
    retreat_started_ = true;
    retreat_target_m_ = std::max(z_min_m_, z_ - limits_.retreat_distance_m);
  }
  const double step = limits_.retreat_speed_m_per_s * std::max(0.0, dt_s);
  z_ = std::max(retreat_target_m_, z_ - step);
  if (z_ <= retreat_target_m_) retreated_.store(true, std::memory_order_release);
  return z_;
}

}  // namespace telenano::haptics
