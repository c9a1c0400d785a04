// The slave side behind one interface: the AFM z positioner that carries the
// cantilever base, with its deflection sensor (thesis Sec. 5.4.1, Eq. 5.8,
// 5.9). Implementations (docs/rig.md): the Nano Simulator in process
// (nano_simulator_slave.hpp), the thesis' DAQ rig on a board or the
// simulated board (daq_rig_slave.hpp), a Nanonis controller over TCP
// (nanonis_slave.hpp).
//
// Sign convention: z (= x_s of the thesis) grows toward the sample; the
// force F_s = k_c zeta is the force the tip applies to the sample, > 0 when
// pushing (compressive) and < 0 when attracted (ERRATA "Conventions").
// Loop-tick functions (read, command_z, hold, retreat, set_xy, advance) are
// noexcept and must not allocate, log or block. The procedures that run
// before or after the loop (measure, deflection_burst, set_soft_limit,
// close, status) may block and do I/O.
//
// Safety (docs/rig.md "Safety"): a slave that talks to hardware keeps its
// own limits (slew rate, soft range, the soft limit past the contact), and
// on a fault of its own latches it, reports it in every sample (`fault`)
// and retreats by itself; the teleoperator calls retreat() on a fault of
// the loop's. Its outputs are left safe by close(), which its destructor
// calls.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace telenano::haptics {

struct SlaveSpecs {
  std::string name;
  double z_min_m = 0, z_max_m = 0;       // stage travel (a rig: its soft range) [m]
  double position_resolution_m = 0;      // stage sensor / positioning step [m]
  double k_c_N_per_m = 0;                // cantilever stiffness
  double S_m_per_V = 0;                  // deflection sensitivity [m/V]
  double deflection_limit_V = 10;        // electronics saturate at +-this [V]
  double force_resolution_N = 0;         // from the deflection noise [N]
  bool simulated = true;                 // advance() integrates a model of the hardware (false: real time)
};

// What the controller sees each tick.
struct SlaveSample {
  double z_m = 0;               // stage position as its sensor reads it [m]
  double deflection_V = 0;      // deflection electronics output [V]
  double force_N = 0;             // k_c * S * deflection_V [N]
  bool deflection_saturated = false;  // |deflection_V| at the +-limit
  double x_m = 0, y_m = 0;      // lateral position as the stage sensors read it, sample frame [m]
  bool fault = false;           // the slave has latched a fault of its own (and retreats)
};

// What only a simulator knows (for the snapshot, plots and tests). A
// model-mediated slave reports its local model's.
struct SlaveTruth {
  double gap_m = 0;             // tip-sample separation (< 0: indentation) [m]
  double deflection_m = 0;      // true cantilever deflection zeta [m]
  double force_N = 0;           // true tip-sample force [N]
  double surface_height_m = 0;  // sample height under the tip [m]
  bool contact = false;
  double tip_x_m = 0, tip_y_m = 0;      // lateral tip position over the sample [m]
  double stage_z_m = 0;         // true stage position (the sensor reads it with noise) [m]
};

// The faults a slave latches itself (SlaveStatus::faults).
enum SlaveFault : std::uint32_t {
  kSlaveFaultLinkLost = 1u << 0,    // the connection closed or failed
  kSlaveFaultReplyLate = 1u << 1,   // no reply within the timeout
  kSlaveFaultOutOfOrder = 1u << 2,  // a reply to another command than the one sent
  kSlaveFaultMalformed = 1u << 3,   // a reply that breaks the protocol
  kSlaveFaultTooSlow = 1u << 4,     // the link's rate fell below the minimum
  kSlaveFaultNonFinite = 1u << 5,   // a NaN or Inf among the measured values
  kSlaveFaultSaturation = 1u << 6,  // a sensor at the rail of its range, or the amplifier saturated
  kSlaveFaultDevice = 1u << 7,      // the board or the controller reported an error
  kSlaveFaultLoop = 1u << 8,        // the loop latched a fault (deadline, NaN) and asked for the retreat
};
constexpr std::size_t kSlaveFaultKinds = 9;
// "link_lost", "reply_late", "out_of_order", "malformed", "too_slow",
// "non_finite", "saturation", "device", "loop".
const char* slave_fault_name(std::size_t bit_index);

struct SlaveStatus {
  std::string kind = "sim";          // sim | comedi | nanonis | net
  std::uint32_t faults = 0;          // latched SlaveFault bits
  std::string fault_message;         // the first fault, one line ("" when none)
  bool retreated = false;            // the retreat after a fault has completed
  // Remote links: requests answered per second and their round trips.
  double io_rate_hz = 0, latency_p50_s = 0, latency_p99_s = 0;
  std::uint64_t requests = 0;
  double soft_limit_z_m = std::numeric_limits<double>::quiet_NaN();  // from the approach (NaN: none)
  // Model-mediated slaves: rms of the local model's force minus the measured one.
  double model_force_rms_error_N = std::numeric_limits<double>::quiet_NaN();
};

class SlaveDevice {
 public:
  virtual ~SlaveDevice() = default;
  virtual const SlaveSpecs& specs() const = 0;
  virtual SlaveSample read() noexcept = 0;
  // The stage input (its closed-loop position reference) [m].
  virtual void command_z(double z_m) noexcept = 0;
  // Keep the stage where it is (faults).
  virtual void hold() noexcept = 0;
  // The lateral position of the tip over the sample (tactile scans) [m].
  virtual void set_xy(double x_m, double y_m) noexcept = 0;
  // Let dt_s pass (simulated slaves integrate; a real one keeps its own
  // time-based duties: slew limits, a retreat in progress, a local model).
  virtual void advance(double t_s, double dt_s) noexcept = 0;
  virtual SlaveTruth truth() const noexcept { return {}; }
  // A fault of the loop's: leave the sample safely. Hardware slaves latch
  // and retract (DAQ: hold the last safe reference, then ramp z away;
  // Nanonis: withdraw); the simulator holds.
  virtual void retreat() noexcept { hold(); }

  // ---- Procedures (before and after the loop; may block) ----------------
  // A measurement taken after this call (a remote slave waits for one).
  virtual SlaveSample measure() { return read(); }
  // n deflection readings [V] sampled at rate_hz by the hardware (the
  // thermal calibration); returns the sample spacing [s] it achieved.
  // telenano::InputError when the slave cannot.
  virtual double deflection_burst(double rate_hz, std::size_t n, std::vector<double>& volts_out);
  // z never further toward the sample than this (set from the approach).
  virtual void set_soft_limit(double z_max_m) { (void)z_max_m; }
  // Any thread, also while the loop runs (the app's status bar polls it):
  // implementations keep what the tick writes in atomics or under a lock
  // the tick never waits on (latency_ring.hpp).
  virtual SlaveStatus status() const { return {}; }
  // Across the network link: how old the slave data read this tick is [s] (0 here).
  virtual double link_delay_s() const noexcept { return 0; }
  // Just before the loop starts (a model-mediated slave aligns its model).
  virtual void begin_loop() {}
  // Leave the outputs safe (idempotent; destructors call it, so a slave
  // whose close runs in its destructor declares it noexcept; the link's
  // NetSlave says goodbye over a socket and may throw).
  virtual void close() {}
};

}  // namespace telenano::haptics
