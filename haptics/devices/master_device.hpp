// Master (haptic) devices behind one interface (after CHAI3D's generic
// device): the home-made 1-DOF linear-motor arm of thesis Sec. 4.2 as a
// simulated "virtual" device, the same arm on the rig through Comedi, and a
// null device so that the loop always has something to talk to.
//
// Sign convention (all devices): x_m > 0 moves the arm toward the sample
// (it commands the tip down), F_op > 0 is the operator pushing the arm that
// way, a motor force > 0 pushes the arm that way too (Eq. 5.7).
//
// Everything a loop tick calls (read, command_*, advance, zero_output) is
// noexcept and must not allocate, log or block beyond the device's own I/O.
#pragma once

#include <string>

namespace telenano::haptics {

// What a device can do, in SI units.
struct MasterSpecs {
  std::string name;                   // e.g. "linear-motor (virtual)"
  double min_position_m = 0;          // arm travel, lower end [m]
  double max_position_m = 0;          // arm travel, upper end [m]
  double max_force_N = 0;             // largest motor force it can command [N]
  double force_sensor_range_N = 0;    // operator-force sensor reads within +-this [N]
  double bandwidth_Hz = 0;            // -3 dB bandwidth of the position-controlled arm [Hz]
  double position_resolution_m = 0;   // position sensor step [m]
  double force_resolution_N = 0;      // operator-force sensor step [N]
  bool simulated = true;              // advance() integrates a model (false: real hardware)

  double range_m() const { return max_position_m - min_position_m; }
};

// One reading of the device's sensors, as the controller sees them.
struct MasterSample {
  double position_m = 0;     // arm position [m] (quantized by the sensor)
  double operator_force_N = 0;  // operator force on the arm [N] (quantized, clipped to the sensor range)
};

class MasterDevice {
 public:
  virtual ~MasterDevice() = default;
  virtual const MasterSpecs& specs() const = 0;

  // Read the sensors (a loop tick calls this first).
  virtual MasterSample read() noexcept = 0;
  // Torque mode: a motor force [N] (the FRS law, Eq. 5.15). Saturated by the
  // device at its maximum.
  virtual void command_force(double force_N) noexcept = 0;
  // Position mode: a reference [m] tracked by the device's own position loop
  // (Eq. 4.5; the VI controller's x_mr, Eq. 5.12).
  virtual void command_position(double x_ref_m) noexcept = 0;
  // Motor off (faults): no force until the next command.
  virtual void zero_output() noexcept = 0;
  // Let dt_s pass: a simulated device integrates its dynamics from t_s to
  // t_s + dt_s; a real device does nothing (time passes by itself).
  virtual void advance(double t_s, double dt_s) noexcept = 0;
  // The motor force currently applied [N] (after saturation), for logs.
  virtual double motor_force_N() const noexcept = 0;
};

// The operator's hand on a simulated device: the force it applies at time
// t_s when the arm is at x_m [m] moving at v [m/s].
class Operator {
 public:
  virtual ~Operator() = default;
  virtual double force_N(double t_s, double x_m, double v_m_per_s) noexcept = 0;
};

}  // namespace telenano::haptics
