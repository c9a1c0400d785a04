#include "physics/stage/piezo_stage.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "physics/numerics/matrix_exponential.hpp"

namespace telenano::physics {

PiezoStageConfig::PiezoStageConfig() {
  // Integral gains for a 2 % settling of about 25 ms (x, y) and 20 ms (z):
  // with the notch the loop is close to first order, t_s ≈ ln(50)/K_i.
  axes[0].resonance_Hz = 250.0;
  axes[0].integral_gain_per_s = 160.0;
  axes[1] = axes[0];
  axes[2].resonance_Hz = 400.0;
  axes[2].integral_gain_per_s = 200.0;
}

StageAxis::StageAxis(const StageAxisConfig& p, double control_period_s, bool closed_loop, std::uint64_t seed)
    : p_(p),
      closed_loop_(closed_loop),
      dt_(control_period_s),
      hysteresis_(p.range_m / 2, p.range_m / 2, p.hysteresis_fraction),
      sensor_hysteresis_(p.range_m / 2, p.range_m / 2, p.sensor_hysteresis_fraction),
      creep_(p.creep_per_decade),
      random_(seed) {
  const double w = 2.0 * std::numbers::pi * p.resonance_Hz;
  // Plant (Eq. 3.7) in [x, v/ω] and s = ω t, zero-order hold on the input:
  // exp of [[0, 1, 0], [−1, −1/Q, 1], [0, 0, 0]] · ω dt.
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(0, 1) = 1.0;
  m(1, 0) = -1.0;
  m(1, 1) = -1.0 / p.quality_factor;
  m(1, 2) = 1.0;
  const Eigen::Matrix4d e = matrix_exponential(m * (w * dt_));
  phi_[0][0] = e(0, 0);
  phi_[0][1] = e(0, 1) / w;
  phi_[1][0] = e(1, 0) * w;
  phi_[1][1] = e(1, 1);
  gamma_[0] = e(0, 2);
  gamma_[1] = e(1, 2) * w;

  // Notch (s² + (ω/Q) s + ω²) / (s² + 2ζ ω s + ω²), Tustin prewarped at ω.
  if (p.notch_damping > 0.0) {
    const double kt = w / std::tan(0.5 * w * dt_), k2 = kt * kt, w2 = w * w;
    const double n1 = w / p.quality_factor, d1 = 2.0 * p.notch_damping * w;
    const double d0 = k2 + d1 * kt + w2;
    nb_[0] = (k2 + n1 * kt + w2) / d0;
    nb_[1] = (2.0 * w2 - 2.0 * k2) / d0;
    nb_[2] = (k2 - n1 * kt + w2) / d0;
    na_[0] = (2.0 * w2 - 2.0 * k2) / d0;
    na_[1] = (k2 - d1 * kt + w2) / d0;
  }
  // Sensor noise: first-order band-limited Gaussian, σ = p-p / 6, clipped
  // at ±p-p/2 so the peak-to-peak never exceeds the specification.
  noise_a_ = std::exp(-2.0 * std::numbers::pi * p.sensor_noise_bandwidth_Hz * dt_);
  noise_b_ = (p.sensor_noise_pp_m / 6.0) * std::sqrt(1.0 - noise_a_ * noise_a_);
  noise_ = (p.sensor_noise_pp_m / 6.0) * random_.gaussian();
  reset(p.range_m / 2);
}

void StageAxis::reset(double position_m) {
  // Closed loop: at rest the sensor reads `position`, so the stage sits
  // where the LVDT's loading curve gives it and the drive holds it there;
  // both curves are monotone and inverted by bisection.
  const auto invert = [this](PrandtlIshlinskii& h, double target) {
    double lo = -p_.range_m, hi = 2.0 * p_.range_m;
    for (int i = 0; i < 200 && hi - lo > 1e-15; ++i) {
      const double mid = 0.5 * (lo + hi);
      h.reset(mid);
      (h.output_m() < target ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  };
  double drive = position_m;
  if (closed_loop_) {
    drive = invert(hysteresis_, invert(sensor_hysteresis_, position_m));
  } else if (p_.open_loop_resolution_m > 0.0) {
    drive = std::round(position_m / p_.open_loop_resolution_m) * p_.open_loop_resolution_m;
  }
  hysteresis_.reset(drive);
  creep_.reset(hysteresis_.output_m());
  sensor_hysteresis_.reset(hysteresis_.output_m());
  drive_ = drive;
  integral_ = drive;
  // Notch at steady state with input and output `drive` (DC gain 1).
  nz_[1] = nb_[2] * drive - na_[1] * drive;
  nz_[0] = nb_[1] * drive - na_[0] * drive + nz_[1];
  x_ = hysteresis_.output_m();
  v_ = 0.0;
  drift_ = 0.0;
  measured_ = sensor_hysteresis_.output_m();
}

void StageAxis::tick(double reference_m, double load_N) {
  // LVDT reading: noise, then quantisation to the sensor resolution.
  if (noise_b_ > 0.0)
    noise_ = std::clamp(noise_a_ * noise_ + noise_b_ * random_.fast_gaussian(), -0.5 * p_.sensor_noise_pp_m,
                        0.5 * p_.sensor_noise_pp_m);
  const double q = p_.sensor_resolution_m;
  const double sensed = sensor_hysteresis_.update(x_) + noise_;
  measured_ = q > 0.0 ? std::round(sensed / q) * q : sensed;

  const double lo = -0.05 * p_.range_m, hi = 1.05 * p_.range_m;  // amplifier limits
  if (closed_loop_) {
    const double e = reference_m - measured_;
    // PI with anti-windup (no integration while pushing into a limit).
    const bool stuck = (drive_ >= hi && e > 0.0) || (drive_ <= lo && e < 0.0);
    if (!stuck) integral_ += p_.integral_gain_per_s * e * dt_;
    const double u = p_.proportional_gain * e + integral_;
    // Notch (DF-II transposed).
    const double y = nb_[0] * u + nz_[0];
    nz_[0] = nb_[1] * u - na_[0] * y + nz_[1];
    nz_[1] = nb_[2] * u - na_[1] * y;
    drive_ = std::clamp(y, lo, hi);
  } else {
    const double r = p_.open_loop_resolution_m;
    drive_ = std::clamp(r > 0.0 ? std::round(reference_m / r) * r : reference_m, lo, hi);
  }

  // Actuator: hysteresis, creep, drift; then the plant over one tick.
  const double actuator = creep_.update(hysteresis_.update(drive_), dt_) + drift_;
  drift_ += p_.drift_m_per_s * dt_;
  const double u = actuator - load_N / p_.stiffness_N_per_m;
  const double x = phi_[0][0] * x_ + phi_[0][1] * v_ + gamma_[0] * u;
  const double v = phi_[1][0] * x_ + phi_[1][1] * v_ + gamma_[1] * u;
  x_ = x;
  v_ = v;
  time_ += dt_;
}

PiezoStage::PiezoStage(const PiezoStageConfig& p) : params_(p), period_s_(1.0 / p.control_rate_Hz) {
  for (int i = 0; i < 3; ++i)
    axes_[i] = StageAxis(p.axes[i], period_s_, p.closed_loop, p.seed * 3 + static_cast<std::uint64_t>(i));
}

void PiezoStage::reset(const Eigen::Vector3d& position_m) {
  for (int i = 0; i < 3; ++i) axes_[i].reset(position_m[i]);
  pending_s_ = 0.0;
}

void PiezoStage::step(double dt_s, const Eigen::Vector3d& reference_m, const Eigen::Vector3d& load_N) noexcept {
  if (!(dt_s > 0.0)) return;
  pending_s_ += dt_s;
  time_s_ += dt_s;
  // Ticks due in this interval (a tiny tolerance absorbs rounding).
  while (pending_s_ >= period_s_ * (1.0 - 1e-9)) {
    for (int i = 0; i < 3; ++i) axes_[i].tick(reference_m[i], load_N[i]);
    pending_s_ -= period_s_;
  }
  pending_s_ = std::max(0.0, pending_s_);
}

Eigen::Vector3d PiezoStage::position_m() const noexcept {
  Eigen::Vector3d x;
  for (int i = 0; i < 3; ++i) x[i] = axes_[i].position_m() + axes_[i].velocity_m_per_s() * pending_s_;
  return x;
}

Eigen::Vector3d PiezoStage::velocity_m_per_s() const noexcept {
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) v[i] = axes_[i].velocity_m_per_s();
  return v;
}

Eigen::Vector3d PiezoStage::measured_m() const noexcept {
  Eigen::Vector3d m;
  for (int i = 0; i < 3; ++i) m[i] = axes_[i].measured_m();
  return m;
}

}  // namespace telenano::physics
