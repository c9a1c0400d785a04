// Scaled bilateral teleoperation controllers, thesis Sec. 5.4.
//
// Both see the master (x_m, operator force F_m) and the slave (z stage
// position x_s, tip force F_s = k_c zeta) and produce a master command and a
// slave stage command. Both use the same force-error drive
//     u = K_f F_m - (1 + K_f) alpha_f F_s   (= tau_m of Eq. 5.15)
// which at balance gives F_m = alpha_f F_s (1 + 1/K_f) + ...
//
// Virtual Impedance (VI, Eq. 5.12, Fig. 5.3): u drives the virtual dynamics
// V(s) = 1 / (M_v s^2 + B_v s + K_v) whose output is the master reference
// x_mr; the slave reference is x_sr = alpha_p x_mr. The master tracks x_mr
// with its own position loop (Eq. 4.5). At steady state against a spring
// F_s = K x_s this gives x_m/x_s = 1/alpha_p (5.13) and, with ERRATA's
// corrected 5.14, F_m/F_s = K_v/(alpha_p K K_f) + alpha_f (1 + 1/K_f).
//
// Force-reflecting servo (FRS, Eq. 5.15): the master motor force is u; the
// slave stage input is tau_s = K_v (alpha_p x_m' - x_s') + K_p (alpha_p x_m - x_s).
// If master and slave follow their commands at steady state (x_m = c tau_m
// with a unit compliance c, x_s = tau_s) and f_s = k_c x_s, this gives Eq.
// 5.16; with the physical master of Eq. 5.7 at rest (tau_m + F_m = 0) the
// force ratio is exactly F_m/F_s = alpha_f instead.
//
// step() is a loop-tick function: noexcept, no allocation.
#pragma once

#include "haptics/control/scaling.hpp"

namespace telenano::haptics {

enum class ControllerKind { VirtualImpedance, ForceReflectingServo };
const char* controller_name(ControllerKind kind);  // "vi" | "frs"

struct ControllerInput {
  double dt_s = 0;
  double master_x_m = 0, master_v_m_per_s = 0;   // master position [m], velocity [m/s]
  double master_F_N = 0;            // operator force [N]
  double slave_x_m = 0, slave_v_m_per_s = 0;   // slave z position [m], velocity [m/s]
  double slave_F_N = 0;            // slave tip force [N]
  double damping_N_s_per_m = 0;  // extra damping from the passivity controller (safety.hpp)
};

struct ControllerOutput {
  bool master_position_mode = false;  // true: track master_position_ref_m; false: apply master_force_N
  double master_force_N = 0;          // tau_m (FRS)
  double master_position_ref_m = 0;   // x_mr (VI)
  double slave_command_m = 0;         // stage input (VI: x_sr; FRS: tau_s)
  double drive_N = 0;                 // u = K_f F_m - (1 + K_f) alpha_f F_s
};

struct VirtualImpedanceGains {
  double M_v_kg = 0.1, B_v_N_s_per_m = 20, K_v_N_per_m = 0, K_f = 20;  // Fig. 6.18
};
struct ForceServoGains {
  double K_p = 10, K_v_s = 0, K_f = 2;  // K_v in s (multiplies a velocity in m/s into m)
  // How tau_s reaches a stage that has its own closed position loop (the
  // thesis' "closed-loop accurate control"): false feeds back the measured
  // x_s each tick, as 5.15 is written (the stage sensor's noise then enters
  // the reference multiplied by K_p, and a stage that settles within a tick
  // makes the sampled loop x_s <- K_p (alpha_p x_m - x_s) diverge for K_p > 1);
  // true uses 5.15 at its fixed point x_s = tau_s,
  // tau_s = [K_p alpha_p x_m + K_v (alpha_p x_m' - x_s')] / (1 + K_p),
  // which keeps 5.16's steady state, x_s = K_p/(1 + K_p) alpha_p x_m.
  bool slave_at_fixed_point = false;
};

class Controller {
 public:
  virtual ~Controller() = default;
  virtual ControllerKind kind() const noexcept = 0;
  virtual ControllerOutput step(const ControllerInput& in) noexcept = 0;
  // Restart at master position x_m, at rest. Positions are relative to where
  // teleoperation started (the Teleoperator subtracts the start positions).
  virtual void reset(double x_m) noexcept = 0;
  const LinearScaling& scaling() const noexcept { return scaling_; }
  void set_scaling(const LinearScaling& s) noexcept { scaling_ = s; }

 protected:
  explicit Controller(const LinearScaling& s) : scaling_(s) {}
  LinearScaling scaling_;
};

class VirtualImpedanceController final : public Controller {
 public:
  VirtualImpedanceController(const VirtualImpedanceGains& gains, const LinearScaling& scaling);
  ControllerKind kind() const noexcept override { return ControllerKind::VirtualImpedance; }
  ControllerOutput step(const ControllerInput& in) noexcept override;
  void reset(double x_m) noexcept override;
  const VirtualImpedanceGains& gains() const noexcept { return gains_; }
  double x_mr_m() const noexcept { return x_mr_; }

 private:
  VirtualImpedanceGains gains_;
  double x_mr_ = 0, v_mr_ = 0;  // V(s) state: master reference and its rate
};

class ForceReflectingServoController final : public Controller {
 public:
  ForceReflectingServoController(const ForceServoGains& gains, const LinearScaling& scaling);
  ControllerKind kind() const noexcept override { return ControllerKind::ForceReflectingServo; }
  ControllerOutput step(const ControllerInput& in) noexcept override;
  void reset(double x_m) noexcept override;
  const ForceServoGains& gains() const noexcept { return gains_; }

 private:
  ForceServoGains gains_;
};

// Closed-form steady states (for tests and the docs).
// ERRATA 5.14 (VI against a spring F_s = K x_s).
double vi_steady_force_ratio(const VirtualImpedanceGains& g, const LinearScaling& s, double K_N_per_m);
// 5.13: x_m / x_s.
double vi_steady_position_ratio(const LinearScaling& s);
// 5.16 (FRS, master with compliance c: x_m = c tau_m; c = 1 m/N as in the thesis).
double frs_steady_force_ratio(const ForceServoGains& g, const LinearScaling& s, double k_c_N_per_m,
                              double master_compliance_m_per_N = 1.0);
double frs_steady_position_ratio(const ForceServoGains& g, const LinearScaling& s);  // x_m / x_s

}  // namespace telenano::haptics
