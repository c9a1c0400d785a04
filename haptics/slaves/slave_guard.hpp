// The safety a hardware slave keeps itself (docs/rig.md "Safety"), shared
// by the DAQ rig and the Nanonis slaves, below whatever the controller
// enforces:
//  - every z reference stays inside the soft range (the travel shrunk by a
//    margin) and never goes further toward the sample than the soft limit
//    the approach set (the contact plus a margin);
//  - references change no faster than the slew limits;
//  - a fault is latched with the first one's message, and starts the
//    retreat: from the last safe reference, z ramps away from the sample by
//    the retreat distance at the retreat speed, then holds.
// All of it is noexcept and allocation-free (the loop tick calls it);
// latch() may come from any thread.
#pragma once

#include <atomic>
#include <cstdint>

#include "haptics/slaves/rig_file.hpp"

namespace telenano::haptics {

class SlaveGuard {
 public:
  SlaveGuard(const SlaveSafetyLimits& limits, double z_min_m, double z_max_m);

  // The soft range, when it is known only after construction (a controller's limits).
  void set_range(double z_min_m, double z_max_m) noexcept;
  // The references start where the stage is (bumpless).
  void start(double z_m, double x_m, double y_m) noexcept;
  // The next z reference toward `z_m` [m] after dt [s] (soft range, soft
  // limit, slew); the last safe reference when faulted.
  double next_z(double z_m, double dt_s) noexcept;
  // The same for x, y (slew only; the caller clamps them to the travel).
  void next_xy(double& x_m, double& y_m, double dt_s) noexcept;
  // z never beyond this toward the sample (kept inside the soft range).
  void set_soft_limit(double z_max_m) noexcept;
  double soft_limit_m() const noexcept { return soft_limit_m_; }
  bool has_soft_limit() const noexcept { return has_soft_limit_; }

  // Latch a fault: the first message stays (copied, at most 200 bytes).
  void latch(std::uint32_t bits, const char* message) noexcept;
  std::uint32_t faults() const noexcept { return faults_.load(std::memory_order_acquire); }
  bool faulted() const noexcept { return faults() != 0; }
  const char* message() const noexcept;
  // During a retreat: the next z reference; retreated() once it got there.
  double retreat_step(double dt_s) noexcept;
  bool retreated() const noexcept { return retreated_.load(std::memory_order_acquire); }
  double retreat_target_m() const noexcept { return retreat_target_m_; }

  double z_reference_m() const noexcept { return z_; }
  double x_reference_m() const noexcept { return x_; }
  double y_reference_m() const noexcept { return y_; }
  double z_min_m() const noexcept { return z_min_m_; }
  double z_max_m() const noexcept { return z_max_m_; }

 private:
  SlaveSafetyLimits limits_;
  double z_min_m_, z_max_m_;
  double soft_limit_m_;
  bool has_soft_limit_ = false;
  double z_ = 0, x_ = 0, y_ = 0;
  double retreat_target_m_ = 0;
  bool retreat_started_ = false;
  std::atomic<std::uint32_t> faults_{0};
  std::atomic<bool> message_taken_{false}, message_ready_{false}, retreated_{false};
  char message_[201] = {};
};

}  // namespace telenano::haptics
