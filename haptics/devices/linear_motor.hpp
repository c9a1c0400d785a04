// The home-made 1-DOF linear-motor master of thesis Sec. 4.2 (Fig. 4.7,
// Table 4.1) as a physical model, and the virtual device built on it.
//
// Motor (Eq. 4.4): X(s)/E_a(s) = K_m K_p / (s (T_m s + 1)). Writing the arm
// as a mass-damper driven by the motor force f = K_e E_a (Eq. 5.7,
// m_m x'' + b_m x' = tau_m + F_m) gives T_m = m_m / b_m and
// K_m K_p = K_e / b_m, so b_m = K_e / (K_m K_p) and m_m = T_m b_m.
// Table 4.1 does not give K_e (the motor force per volt); we take the one at
// which the +-10 V amplifier reaches the +-18 N the force sensor can read
// (K_e = 1.8 N/V; a named parameter).
// Position loop (Eq. 4.5): E_a = G (x_ref - x), closed loop
// M(s) = a^2 / (s^2 + b s + a^2), b = 1/T_m, a^2 = G K_m K_p / T_m.
// ERRATA: with Table 4.1 this is heavily overdamped; its -3 dB bandwidth is
// computed here (about 1.32 Hz), not the table's "~30 Hz".
#pragma once

#include <string>
#include <vector>

#include "haptics/devices/master_device.hpp"
#include "physics/core/json.hpp"
#include "physics/params/field_schema.hpp"

namespace telenano::haptics {

struct LinearMotorParams {
  double K_m_rad_per_s_per_V = 29.41;     // motor speed constant (Table 4.1)
  double K_p_m_per_rad = 2.79e-5;         // transmission, rad -> m (Table 4.1)
  double T_m_s = 0.0011;                  // motor time constant (Table 4.1)
  double G_V_per_m = 10000;               // position-loop gain (Sec. 4.2)
  double amplifier_limit_V = 10;          // armature voltage saturation
  double force_constant_N_per_V = 1.8;    // K_e (assumption, see above)
  double coulomb_friction_N = 0;          // Table 4.1 lists "+-3.15 Nm"; off by default
  double min_position_m = -0.01;          // 20 mm range (Sec. 5.1.1), centred
  double max_position_m = 0.01;
  bool end_stops = true;                  // the arm stops at the range ends
  double position_resolution_m = 40e-6;   // 0.004 cm (Sec. 5.1.1)
  double force_resolution_N = 0.1;        // strain gauges (Sec. 5.1.1)
  double force_sensor_range_N = 18;       // +-18 N (Sec. 5.1.1)
  double max_substep_s = 1e-4;            // integration step inside advance()

  double damping_N_s_per_m() const { return force_constant_N_per_V / (K_m_rad_per_s_per_V * K_p_m_per_rad); }
  double mass_kg() const { return T_m_s * damping_N_s_per_m(); }
  double max_force_N() const { return force_constant_N_per_V * amplifier_limit_V; }
};

// Check every field against its row (key, unit, range, doc:
// linear_motor_fields()); telenano::InputError naming the key, the value
// and the range otherwise.
void validate(const LinearMotorParams& p);
// The rows (for docs and tools); end_stops is the one boolean beside them.
std::vector<physics::NumberField> linear_motor_fields();
// Read a parameter object (keys as the struct fields, e.g. "T_m_s"); unknown
// keys and out-of-range values are errors naming the key.
LinearMotorParams linear_motor_params_from_json(const json::Value& object, const std::string& source);
json::Value to_json(const LinearMotorParams& p);

// Closed-loop position response of Eq. 4.5: coefficients and -3 dB bandwidth.
struct PositionLoop {
  double a2_per_s2 = 0;  // a^2 = G K_m K_p / T_m
  double b_per_s = 0;    // b = 1 / T_m
  double damping_ratio() const;
  // |M(j w)| = 1/sqrt(2): w^2 = [-(b^2 - 2a^2) + sqrt((b^2 - 2a^2)^2 + 4a^4)] / 2.
  double bandwidth_Hz() const;
};
PositionLoop position_loop(const LinearMotorParams& p);

// What a linear-motor master with these parameters can do (travel, forces,
// the Eq. 4.5 bandwidth, sensor steps); the virtual one and the Comedi rig
// differ only in `name` and `simulated`.
MasterSpecs linear_motor_specs(const LinearMotorParams& p, const std::string& name, bool simulated);

// The linear-motor arm simulated, with an operator's hand on it: the master
// of training mode. Torque mode applies K_e * sat(f/K_e); position mode runs
// the analog P loop of Eq. 4.5 with the amplifier saturation, integrated in
// sub-steps (exact for the mass-damper over each sub-step).
class VirtualMasterDevice final : public MasterDevice {
 public:
  // `hand` may be null (no operator: F_op = 0). It is not owned.
  VirtualMasterDevice(const LinearMotorParams& params, Operator* hand, double x0_m = 0);

  const MasterSpecs& specs() const override { return specs_; }
  MasterSample read() noexcept override;
  void command_force(double force_N) noexcept override;
  void command_position(double x_ref_m) noexcept override;
  void zero_output() noexcept override;
  void advance(double t_s, double dt_s) noexcept override;
  double motor_force_N() const noexcept override { return motor_force_N_; }

  void set_operator(Operator* hand) noexcept { hand_ = hand; }
  // True state (for tests and logs): unquantized position and velocity, the
  // operator force of the last sub-step.
  double true_position_m() const noexcept { return x_m_; }
  double true_velocity_m_per_s() const noexcept { return v_m_per_s_; }
  double true_operator_force_N() const noexcept { return F_op_N_; }
  const LinearMotorParams& params() const noexcept { return params_; }

 private:
  enum class Mode { Off, Force, Position };
  double quantize(double value, double step) const noexcept;
  double armature_voltage(double x) const noexcept;

  LinearMotorParams params_;
  MasterSpecs specs_;
  Operator* hand_;
  double mass_kg_, damping_N_s_per_m_;
  Mode mode_ = Mode::Off;
  double force_cmd_N_ = 0, x_ref_m_ = 0;
  double x_m_, v_m_per_s_ = 0, F_op_N_ = 0, motor_force_N_ = 0;
};

}  // namespace telenano::haptics
