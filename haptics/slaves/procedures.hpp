// Procedures a hardware slave runs off the loop (docs/rig.md): the pacing
// clock and the approach.
//
// ProcedureClock: a procedure waits in ticks; each tick the slave advances
// (a simulated slave integrates its model; a real one does its time-based
// duties) and, for a real slave, the clock sleeps to the tick's wall-clock
// deadline (and never makes a tick shorter than its length). So one
// procedure runs on the simulated board as fast as the machine goes, and on
// the rig in real time.
//
// approach_surface: z moves toward the sample at the approach speed until
// the deflection has left its free baseline by the contact threshold (the
// jump to contact or the first repulsive rise); the contact z sets the
// slave's soft limit (contact + soft_limit_beyond_contact_m); then z backs
// off to `gap_m` above the contact, or presses to a preload. Throws
// telenano::InputError when no surface is found within the travel allowed,
// or when the slave faults on the way.
#pragma once

#include <atomic>
#include <chrono>
#include <string>
#include <vector>

#include "haptics/slaves/rig_file.hpp"
#include "haptics/slaves/slave_device.hpp"

namespace telenano::haptics {

class ProcedureClock {
 public:
  explicit ProcedureClock(SlaveDevice& slave, double tick_s = 1e-3);
  // Let `duration_s` pass, tick by tick.
  void wait(double duration_s);
  // One tick.
  void tick();
  double now_s() const noexcept { return t_s_; }
  double tick_s() const noexcept { return tick_s_; }
  // Set: wait() throws telenano::InputError("interrupted") when it turns true (SIGINT/SIGTERM).
  void set_stop_flag(const std::atomic<bool>* stop) noexcept { stop_ = stop; }
  // Set: each tick stores now_s() there (another thread's progress readout).
  void set_time_out(std::atomic<double>* t_s) noexcept { time_out_ = t_s; }

 private:
  SlaveDevice& slave_;
  double tick_s_, t_s_ = 0;
  bool real_time_;
  std::chrono::steady_clock::time_point deadline_;
  const std::atomic<bool>* stop_ = nullptr;
  std::atomic<double>* time_out_ = nullptr;
};

struct ApproachResult {
  double baseline_V = 0;       // the free deflection reading
  double contact_z_m = 0;      // stage z where contact was found
  double soft_limit_z_m = 0;   // set on the slave
  double final_z_m = 0;        // where z was left
  double travel_m = 0;         // how far the approach went
  double time_s = 0;
};

// `gap_m` > 0: back off to that gap above the contact; `preload_N` > 0
// instead: press until F_s reaches it (slowly, at a tenth of the speed).
ApproachResult approach_surface(SlaveDevice& slave, ProcedureClock& clock, const ApproachConfig& approach,
                                const SlaveSafetyLimits& limits, double gap_m, double preload_N = 0);

// A push on the rig (thesis Sec. 7.3.3, 7.6: the stage moves the sample
// under the tip at a constant speed while the deflection records zeta_z):
// in contact at `load_N` (an approach to that preload first), the lateral
// reference moves by `distance_m` along +y at `speed_m_per_s`; every tick
// one row. A fault ends it early: `fault` holds why, the rows so far stay.
struct RigPushRow {
  double t_s = 0, x_m = 0, y_m = 0, z_m = 0, deflection_V = 0, zeta_z_m = 0, force_N = 0;
};
struct RigPush {
  std::vector<RigPushRow> rows;
  ApproachResult approach;
  std::string fault;  // "" when it ran to the end
};
RigPush push_on_rig(SlaveDevice& slave, ProcedureClock& clock, const ApproachConfig& approach,
                    const SlaveSafetyLimits& limits, double load_N, double distance_m, double speed_m_per_s);

// Moves the z reference to `z_m` at `speed_m_per_s` and lets it settle for
// `settle_s`; InputError when the slave faults.
void move_z(SlaveDevice& slave, ProcedureClock& clock, double z_m, double speed_m_per_s, double settle_s = 0.05);

}  // namespace telenano::haptics
