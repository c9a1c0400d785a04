// The slave side behind one interface: the AFM z positioner that carries the
// cantilever base, with its deflection sensor (thesis Sec. 5.4.1, Eq. 5.8,
// 5.9). Implementations: the Nano Simulator (haptics/slaves/nano_simulator_slave.hpp),
// later the real rig.
//
// Sign convention: z (= x_s of the thesis) grows toward the sample; the
// force F_s = k_c zeta is the force the tip applies to the sample, > 0 when
// pushing (compressive) and < 0 when attracted (ERRATA "Conventions").
// Loop-tick functions are noexcept and must not allocate or log.
#pragma once

#include <string>

namespace telenano::haptics {

struct SlaveSpecs {
  std::string name;
  double z_min_m = 0, z_max_m = 0;       // stage travel [m]
  double position_resolution_m = 0;      // stage sensor / positioning step [m]
  double k_c_N_per_m = 0;                // cantilever stiffness
  double S_m_per_V = 0;                  // deflection sensitivity [m/V]
  double deflection_limit_V = 10;        // electronics saturate at +-this [V]
  double force_resolution_N = 0;         // from the deflection noise [N]
  bool simulated = true;
};

// What the controller sees each tick.
struct SlaveSample {
  double z_m = 0;               // stage position as its sensor reads it [m]
  double deflection_V = 0;      // deflection electronics output [V]
  double force_N = 0;             // k_c * S * deflection_V [N]
  bool deflection_saturated = false;  // |deflection_V| at the +-limit
};

// What only a simulator knows (for the snapshot, plots and tests).
struct SlaveTruth {
  double gap_m = 0;             // tip-sample separation (< 0: indentation) [m]
  double deflection_m = 0;      // true cantilever deflection zeta [m]
  double force_N = 0;           // true tip-sample force [N]
  double surface_height_m = 0;  // sample height under the tip [m]
  bool contact = false;
  double tip_x_m = 0, tip_y_m = 0;      // lateral tip position over the sample [m]
  double stage_z_m = 0;         // true stage position (the sensor reads it with noise) [m]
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
  // Let dt_s pass (simulated slaves integrate; a real one does nothing).
  virtual void advance(double t_s, double dt_s) noexcept = 0;
  virtual SlaveTruth truth() const noexcept { return {}; }
};

}  // namespace telenano::haptics
