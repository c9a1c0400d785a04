// The thesis' teleoperation experiments as headless scenarios (issue 5):
//   touch-si         Sec. 6.7.1, Fig. 6.17: FRS, K_f = 2, H = 0.6 um,
//                    alpha_p = 4e-3, alpha_f = 2e6, preset thesis-6.7.1
//   touch-mica       Fig. 6.18: VI, M_v = 0.1 kg, B_v = 20 N s/m, K_v = 0,
//                    alpha_p = 15e-9, alpha_f = 1e8, K_f = 20, initial gap
//                    10 nm, preset thesis-table-6.2
//   tactile-grating  Sec. 6.7.2: FRS, alpha_p = 1e-6, alpha_f = 1e6, K_f = 10,
//   tactile-qdots    a grating / quantum dots scanned under the tip in contact
// Each runs the virtual linear-motor master with a scripted operator against
// the Nano Simulator, on the simulated clock (as fast as it can) or in real
// time, and summarizes the run (errors between master and scaled slave after
// contact, steady-state ratios against the ideal response of Eq. 5.11).
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "haptics/control/controllers.hpp"
#include "haptics/control/safety.hpp"
#include "haptics/devices/linear_motor.hpp"
#include "haptics/devices/operators.hpp"
#include "haptics/loop/fixed_rate_loop.hpp"
#include "haptics/loop/loop_stats.hpp"
#include "haptics/session/teleop_snapshot.hpp"
#include "haptics/slaves/nano_simulator_slave.hpp"
#include "haptics/slaves/procedures.hpp"
#include "haptics/slaves/slave_device.hpp"
#include "physics/imaging/virtual_sample.hpp"
#include "physics/params/params.hpp"

namespace telenano::haptics {

class Teleoperator;

struct ScenarioSetup {
  std::string name;
  std::string preset;                 // parameter set (assets/params/<preset>.json)
  std::string preset_overrides;       // "key=value,..." applied on top (documented per scenario)
  ControllerKind controller = ControllerKind::ForceReflectingServo;
  LinearScaling scaling;
  VirtualImpedanceGains vi;
  ForceServoGains frs;
  double initial_gap_m = 10e-9;
  double preload_N = 0;               // > 0: approach to this tip force before teleoperation
  std::string default_operator;       // "builtin:..." used without --operator
  double duration_s = 6;
  LinearMotorParams master;           // the virtual device
  SafetyConfig safety;
  // Tactile scans: the sample and the straight scan over it.
  bool tactile = false;
  physics::SampleSpec sample;
  double scan_x0_m = 0, scan_x1_m = 0, scan_y_m = 0, scan_start_s = 0, scan_speed_m_per_s = 0;
  double curve_gap_max_m = 100e-9;    // plots: F_s(h) shown for gaps below this
  std::vector<std::string> notes;     // where the setup departs from the thesis, and why
};

// The four scenarios by name; telenano::InputError for another name.
ScenarioSetup scenario_setup(const std::string& name);
const char* scenario_names();  // "touch-si|touch-mica|tactile-grating|tactile-qdots"

struct ScenarioRunOptions {
  ControllerKind controller = ControllerKind::ForceReflectingServo;
  double duration_s = 6;
  double rate_hz = 1000;
  bool realtime = false;
  int cpu = -1;              // real time: pin the loop thread to this CPU (-1: no)
  int watchdog_periods = LoopConfig{}.watchdog_periods;  // real time: the loop's watchdog N
  Operator* hand = nullptr;  // the operator (not owned)
  // Another slave than the in-process Nano Simulator (not owned): a rig
  // (docs/rig.md) or across the link (docs/network.md). A slave that is not
  // simulated runs the loop on the wall clock.
  SlaveDevice* slave = nullptr;
  // Set: the slave is first approached to the scenario's gap (or preload).
  std::optional<ApproachConfig> approach;
  SlaveSafetyLimits limits;                   // the approach's soft limit past the contact
  const std::atomic<bool>* stop = nullptr;  // real time: stop early when it turns true
  // Called with the teleoperator before the loop runs (a link slave watches its record).
  std::function<void(Teleoperator&)> attach;
};

struct ScenarioSummary {
  double contact_time_s = 0;        // first tick in contact (NaN: never)
  double rms_position_error_m = 0;  // rms(x_s - alpha_p x_m) after contact
  double rms_force_error_N = 0;     // rms(F_m - alpha_f F_s) after contact
  double steady_force_ratio = 0;    // F_m / (alpha_f F_s) at steady state in contact (NaN: none)
  double steady_position_ratio = 0; // x_s / (alpha_p x_m) there
  double steady_window_start_s = 0, steady_window_end_s = 0;
  double max_F_m_N = 0;             // largest |F_m|
  std::vector<std::uint64_t> fault_ticks;  // per fault kind (safety.hpp)
  double rate_hz = 0;
  std::uint64_t deadline_misses = 0;
  double p99_period_error_s = 0;    // |period error|, 99th percentile
  double median_compute_s = 0;
};

struct ScenarioRun {
  std::vector<TeleopRecord> records;
  ScenarioSummary summary;
  LoopStats stats;
  std::string scheduling;           // "simulated clock" or the thread's scheduling
  std::uint64_t dropped_records = 0;
  std::vector<std::string> warnings;
  std::optional<ApproachResult> approach;  // when the slave was approached first
  bool realtime = false;                    // the loop ran on the wall clock
};

// The Nano Simulator's options for a scenario (its gap, preload, contact
// model; for a tactile one the reachable surface, computed into `surface`,
// which must outlive the options): the in-process slave's, and a
// model-mediated slave's model.
NanoSimulatorOptions scenario_slave_options(const ScenarioSetup& setup, const physics::Params& params,
                                            core::HeightMap& surface);

// Runs the scenario with the parameter set already loaded (the preset of
// the setup, with its overrides). Throws telenano::InputError for bad options.
ScenarioRun run_scenario(const ScenarioSetup& setup, const physics::Params& params, const ScenarioRunOptions& options);

// The summary of a record sequence (exposed for tests); the master's sensor
// step widens the position tolerance of the steady-state search.
ScenarioSummary summarize(const std::vector<TeleopRecord>& records, const LinearScaling& scaling,
                          double master_resolution_m = 0);

}  // namespace telenano::haptics
