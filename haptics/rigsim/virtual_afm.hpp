// The virtual AFM behind `telenano rig-sim`: the Nano Simulator (stage with
// its PI loop, cantilever with thermal noise, sample with surface forces and
// contact, deflection electronics) as a controller would expose it, in the
// Nanonis terms the server speaks (haptics/rigsim/rig_sim_server.hpp):
//   Z (m):  the tip's Z, growing away from the sample (Nanonis' sense):
//           Z = travel/2 - x_s with x_s the stage position toward the sample,
//           so the limits are +-travel/2 and a withdraw goes to +travel/2;
//   X, Y (m): the sample point under the tip (the scan frame's coordinates);
//   Deflection (V): the amplifier output of Eq. 3.2;
//   a Z controller (integral, on the deflection setpoint) that starts off.
// A thread steps the simulation at 1 kHz in real time, as hardware runs;
// every accessor takes the one lock. The Follow-Me move ramps the lateral
// reference at its speed; a withdraw ramps Z up at the withdraw rate.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "haptics/slaves/nano_simulator_slave.hpp"
#include "physics/core/height_map.hpp"
#include "physics/core/no_copy.hpp"
#include "physics/params/params.hpp"

namespace telenano::rigsim {

struct VirtualAfmOptions {
  double gap_m = 1e-6;                  // the tip this far above the surface at the start
  core::HeightMap surface;              // the surface the tip apex reaches (empty: flat)
  core::HeightMap scan;                 // what Scan.FrameDataGrab returns for Z (empty: a flat frame)
  double x0_m = 0, y0_m = 0;            // the tip over this sample point at the start
  std::uint64_t seed = 1;
  double step_s = 1e-3;                 // the simulation thread's step
};

class VirtualAfm : core::NoCopy {
 public:
  VirtualAfm(const physics::Params& params, VirtualAfmOptions options);
  ~VirtualAfm();

  // The signals (Signals.NamesGet): 128 names; Z, Deflection, X, Y among them.
  const std::vector<std::string>& signal_names() const { return names_; }
  static constexpr int kZ = 2, kDeflection = 3, kX = 4, kY = 5;
  // NaN for an index outside 0..127.
  double signal(int index);

  // Z controller and Z.
  bool z_controller_on();
  void set_z_controller(bool on);
  double z_m();                                  // from the LVDT
  // False (and nothing done) while the Z controller is on.
  bool set_z(double z_m);
  double z_high_m() const { return 0.5 * travel_m_; }
  double z_low_m() const { return -0.5 * travel_m_; }
  void set_setpoint(double deflection_V);
  double setpoint();
  void withdraw();                                // controller off, Z up to the high limit
  bool withdrawing();
  int z_status();                                 // 1 off, 2 on, 6 withdrawing

  // Follow Me.
  void move_xy(double x_m, double y_m);
  bool moving();
  void stop_xy();
  std::pair<double, double> xy_m();               // from the LVDTs
  void set_speed(double m_per_s, bool custom);
  std::pair<double, bool> speed();

  // The scan frame and its data (row 0 the top line).
  const core::HeightMap& scan() const { return options_.scan; }
  // A burst of the deflection [V] at dt (the stage held).
  std::vector<float> deflection_burst(double dt_s, std::size_t n);

  // Truth, for tests.
  haptics::SlaveTruth truth();

 private:
  void run();
  void step(double dt_s);  // under the lock
  haptics::NanoSimulatorSlave& sim() { return *sim_; }

  VirtualAfmOptions options_;
  std::unique_ptr<haptics::NanoSimulatorSlave> sim_;
  std::vector<std::string> names_;
  double travel_m_ = 100e-6;
  std::mutex mutex_;
  double z_ref_m_ = 0;            // stage reference x_s (toward the sample)
  bool controller_on_ = false, withdrawing_ = false;
  double setpoint_V_ = 0, withdraw_rate_m_per_s_ = 500e-6;
  double x_ref_m_ = 0, y_ref_m_ = 0, x_target_m_ = 0, y_target_m_ = 0;
  double speed_m_per_s_ = 1e-6, scan_speed_m_per_s_ = 1e-6;
  bool custom_speed_ = false;
  double t_s_ = 0;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace telenano::rigsim
