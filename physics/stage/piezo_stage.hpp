// The XYZ piezo stage (Sec. 3.5, 5.4.1). Each axis is the second-order
// system of Eq. 3.7 / 5.8,
//     (1/ω²) ẍ + (1/(ω Q)) ẋ + x = τ − F/k_s,
// with f = 250 Hz for x and y, 400 Hz for z (Eq. 3.7; Eq. 5.8 says 450 Hz,
// ERRATA) and Q = 20; τ is the actuator's displacement command and F the
// load on the stage (the tip force; F/k_s puts the thesis' "τ − F_s" in
// metres with k_s = m_s ω² the stage stiffness).
//
// Closed loop (the PI P-762.3L stage): an analog-style PI controller on the
// LVDT reading, followed by a notch filter at the axis resonance (a PI
// loop alone cannot settle a Q = 20 axis in 25 ms: the loop gain at the
// resonance forces K_i < ω/Q, i.e. a 2 % settling time above 50 ms for
// 250 Hz; the notch makes the plant well damped and K_i free). The LVDT
// reading has 10 nm resolution and 20 nm peak-to-peak seeded noise.
// The defaults settle a 0.5 µm step in about 25 ms (x, y) and 20 ms (z).
//
// Open loop: the drive goes straight to the actuator with 1 nm resolution,
// through the piezo's hysteresis (Prandtl–Ishlinskii, 4 % of the range,
// Table 3.2) and creep, plus a constant drift. In closed loop the same
// nonlinearities sit inside the loop, which removes them at steady state;
// what remains is the sensor's own hysteresis (0.1 %, Table 3.2), which the
// loop faithfully follows.
//
// Internally the controller runs at a fixed rate (default 20 kHz, well above
// the thesis' < 1 ms sampling) with the plant discretised exactly (zero-
// order hold); step() runs as many control ticks as the elapsed time holds,
// so any outer rate works. step() allocates nothing and never throws.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "physics/core/seeded_random.hpp"
#include "physics/stage/piezo_hysteresis.hpp"

namespace telenano::physics {

struct StageAxisConfig {
  double resonance_Hz = 250.0;      // f (Eq. 3.7)
  double quality_factor = 20.0;     // Q (Eq. 3.7, 5.8)
  double stiffness_N_per_m = 1e6;   // k_s, only for the load term F/k_s
  double range_m = 100e-6;          // travel, centred at range/2
  // Closed loop.
  double integral_gain_per_s = 160.0;  // K_i of the PI
  double proportional_gain = 0.0;      // K_p of the PI (dimensionless)
  double notch_damping = 0.7;          // damping ratio of the notch's poles; 0 = no notch
  double sensor_resolution_m = 10e-9;  // LVDT (Sec. 3.5)
  double sensor_noise_pp_m = 20e-9;    // peak-to-peak (Sec. 3.5)
  double sensor_noise_bandwidth_Hz = 2000.0;
  // The LVDT's own hysteresis (Table 3.2: < 0.1 % closed loop): the loop
  // follows the sensor, so this is what remains of hysteresis in closed loop.
  double sensor_hysteresis_fraction = 0.001;
  // Open loop.
  double open_loop_resolution_m = 1e-9;  // Sec. 5.4.1
  double hysteresis_fraction = 0.04;     // Table 3.2, < 4 %
  double creep_per_decade = 0.01;        // fraction of a move per decade of time
  double drift_m_per_s = 0.0;            // thermal drift
};

struct PiezoStageConfig {
  std::array<StageAxisConfig, 3> axes;  // x, y, z
  bool closed_loop = true;
  double control_rate_Hz = 20000.0;
  std::uint64_t seed = 1;
  PiezoStageConfig();  // x, y: 250 Hz, K_i for 25 ms; z: 400 Hz, K_i for 20 ms
};

// One axis; PiezoStage holds three.
class StageAxis {
 public:
  StageAxis() = default;
  StageAxis(const StageAxisConfig& p, double control_period_s, bool closed_loop, std::uint64_t seed);
  void reset(double position_m);
  // One control tick with reference r and load F.
  void tick(double reference_m, double load_N);
  double position_m() const { return x_; }
  double velocity_m_per_s() const { return v_; }
  double measured_m() const { return measured_; }
  double drive_m() const { return drive_; }

 private:
  StageAxisConfig p_;
  bool closed_loop_ = true;
  double dt_ = 5e-5;
  // Plant: exact ZOH transition [x, v] ← Φ [x, v] + Γ u.
  double phi_[2][2] = {{1, 0}, {0, 1}}, gamma_[2] = {0, 0};
  // Notch biquad (Tustin, prewarped at ω), direct form II transposed.
  double nb_[3] = {1, 0, 0}, na_[2] = {0, 0}, nz_[2] = {0, 0};
  double noise_a_ = 0, noise_b_ = 0, noise_ = 0;
  double integral_ = 0, drive_ = 0, x_ = 0, v_ = 0, measured_ = 0, time_ = 0, drift_ = 0;
  PrandtlIshlinskii hysteresis_;
  PrandtlIshlinskii sensor_hysteresis_;
  PiezoCreep creep_;
  core::SeededRandom random_;
};

class PiezoStage {
 public:
  explicit PiezoStage(const PiezoStageConfig& p = PiezoStageConfig());
  // At rest at `position` with the reference there.
  void reset(const Eigen::Vector3d& position_m);
  // Advance by dt toward `reference` (held over dt) under the load `force`.
  void step(double dt_s, const Eigen::Vector3d& reference_m,
            const Eigen::Vector3d& load_N = Eigen::Vector3d::Zero()) noexcept;
  // Actual position (what the sample or tip sees), extrapolated from the
  // last control tick with its velocity.
  Eigen::Vector3d position_m() const noexcept;
  Eigen::Vector3d velocity_m_per_s() const noexcept;
  // Sensor reading at the last tick (closed loop: LVDT; open loop: the same
  // sensor, unused by the control).
  Eigen::Vector3d measured_m() const noexcept;
  double time_s() const noexcept { return time_s_; }
  const PiezoStageConfig& params() const { return params_; }

 private:
  PiezoStageConfig params_;
  std::array<StageAxis, 3> axes_;
  double period_s_;
  double pending_s_ = 0.0;  // time since the last tick
  double time_s_ = 0.0;
};

}  // namespace telenano::physics
