#include "haptics/slaves/push3d_slave.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "physics/core/error.hpp"
#include "physics/params/dynamics_params.hpp"

namespace telenano::haptics {

using Eigen::Vector2d;
using Eigen::Vector3d;

namespace {

physics::ProbeSimulatorOptions probe_options(const Push3dSlaveConfig& c) {
  physics::ProbeSimulatorOptions o;
  o.model = c.params.interaction.contact_model;
  o.stepping = physics::CantileverStepping::quasi_static;
  o.initial_gap_m = c.start_height_m;
  o.seed = c.seed;
  return o;
}

// The lateral stage position the probe is told (it models no lateral motion).
constexpr double kProbeXY_m = 50e-6;
// A push ends when the tip backs off by this much from its deepest travel.
constexpr double kBackOff_m = 20e-9;

}  // namespace

Push3dSlave::Push3dSlave(const Push3dSlaveConfig& config)
    : config_(config),
      model_(physics::make_push_model(config.params, config.push_options)),
      probe_(config.params, probe_options(config)),
      electronics_(physics::deflection_electronics(config.params)),
      noise_(config.seed ^ 0x51ed27a3c4f9b1e5ULL) {
  if (!(config.start_height_m > 0)) throw InputError("push-3d slave: the tip must start above the substrate");
  if (!(config.particle_clearance_m > 0) || !std::isfinite(config.particle_clearance_m + config.particle_bearing_deg))
    throw InputError("push-3d slave: the particle must start beyond the contact distance (clearance > 0)");
  const physics::PushState s = physics::initial_push_state(model_);
  contact_distance_m_ = s.tip_rest_m.x() - s.particle_m.x();
  const double bearing = config.particle_bearing_deg * std::numbers::pi / 180.0;
  particle_start_m_ = (contact_distance_m_ + config.particle_clearance_m) * Vector2d(std::cos(bearing), std::sin(bearing));
  probe_.reset(0.0, kProbeXY_m, kProbeXY_m, 0.0);
  z0_measured_m_ = probe_.reading().stage_measured_m;
  push_stiffness_ = model_.frame.compliance_m_per_N.inverse();
  truth_.particle_m = particle_start_m_;
  truth_.tip_height_m = probe_.truth().gap_m;
  sense();
}

double Push3dSlave::lateral_stiffness_N_per_m() const noexcept {
  return 1.0 / model_.cantilever_compliance_m_per_N(0, 0);
}

double Push3dSlave::lateral_sensitivity_m_per_V() const noexcept {
  const physics::CantileverParams& c = config_.params.cantilever;
  return config_.params.electronics.sensitivity_m_per_V * 3.0 * c.length_z_m / (2.0 * c.length_y_m);
}

void Push3dSlave::command(const std::array<double, 3>& reference_m) noexcept {
  for (double v : reference_m)
    if (!std::isfinite(v)) return;
  reference_m_ = reference_m;
}

void Push3dSlave::advance(double dt_s) noexcept {
  if (!(dt_s > 0)) return;
  time_s_ += dt_s;
  truth_.tip_m = Vector2d(reference_m_[0], reference_m_[1]);  // the ideal lateral stage
  probe_.step(dt_s, reference_m_[2], kProbeXY_m, kProbeXY_m, 0.0);
  truth_.tip_height_m = probe_.truth().gap_m;
  truth_.substrate_contact = probe_.truth().in_contact;
  update_push(dt_s);
  sense();
}

// The particle: contact, one step of Eq. 7.11 along d, release (the virtual
// task rig's rule, app/tasks/task_rig.hpp, with d the line of centres).
void Push3dSlave::update_push(double dt_s) noexcept {
  const Vector2d q = truth_.tip_m;
  const double R = model_.particle_radius_m;
  const bool below_top = truth_.tip_height_m < 2 * R;
  if (!truth_.particle_contact) {
    const Vector2d r = truth_.particle_m - q;
    if (!below_top || r.norm() > contact_distance_m_ || !(r.norm() > 0)) return;
    truth_.particle_contact = true;
    ++truth_.pushes;
    const Vector2d d = r.normalized();
    truth_.direction = d;
    truth_.push_direction_rad =
        physics::push_direction_rad(d, config_.cantilever_angle_deg * std::numbers::pi / 180.0);
    push_state_ = physics::initial_push_state(model_, truth_.push_direction_rad);
    push_stiffness_ = push_state_.frame.compliance_m_per_N.inverse();
    contact_tip_m_ = q - (contact_distance_m_ - r.norm()) * d;  // the overlap counts as travel done
    particle_start_m_ = truth_.particle_m;
    max_travel_m_ = 0;
  }
  const Vector2d d = truth_.direction;
  const double travel = (q - contact_tip_m_).dot(d);
  physics::step_push(model_, push_state_, dt_s, (travel - push_state_.stage_m) / dt_s);
  truth_.push = physics::observe(model_, push_state_);
  truth_.particle_m = particle_start_m_ + truth_.push.pushed_m * d;
  max_travel_m_ = std::max(max_travel_m_, travel);
  const Vector2d r = truth_.particle_m - q;
  const double beside = (r - r.dot(d) * d).norm();
  if (!below_top || travel < max_travel_m_ - kBackOff_m || beside > contact_distance_m_) {
    truth_.particle_contact = false;
    truth_.push = physics::PushSample{};
  }
}

// The two deflection channels and the forces read from them.
void Push3dSlave::sense() noexcept {
  const physics::PushSample& p = truth_.push;
  const double pp = config_.params.electronics.noise_pp_V;
  const double S = config_.params.electronics.sensitivity_m_per_V, k_c = k_c_N_per_m();
  const double zeta_z = probe_.truth().deflection_m + p.zeta_z_m;
  const physics::DeflectionReading normal =
      physics::read_deflection(electronics_, zeta_z, pp > 0 ? pp * (noise_.uniform() - 0.5) : 0.0);
  // The torsional channel sees zeta_lateral / S_lateral volts: the same
  // electronics at the deflection that gives that many volts.
  const double S_lateral = lateral_sensitivity_m_per_V();
  const physics::DeflectionReading lateral = physics::read_deflection(
      electronics_, p.zeta_lateral_m * S / S_lateral, pp > 0 ? pp * (noise_.uniform() - 0.5) : 0.0);
  const double zeta_z_read = physics::deflection_from_output_m(normal.output_V, S);
  const double zeta_lateral_read = physics::deflection_from_output_m(lateral.output_V, S_lateral);
  truth_.zeta_lateral_m = p.zeta_lateral_m;

  // In the plane: u in the push frame from the three deflections, F = K u,
  // its (e_s, e_l) part on the sample (e_s = -d, e_l = (d_y, -d_x)).
  const Vector2d d = truth_.direction, e_l(d.y(), -d.x());
  auto on_sample = [&](double zeta_lat, double zeta_z_push) {
    const physics::PushFrame& f = push_state_.frame;
    const Vector3d u = p.zeta_y_m * f.beam_axis + zeta_z_push * f.normal_axis + zeta_lat * f.lateral_axis;
    const Vector3d on_tip = push_stiffness_ * u;
    return Vector2d(on_tip.x() * d - on_tip.y() * e_l);  // the tip on the particle = -(on the tip)
  };
  Vector2d sensed(0, 0), exact(0, 0);
  if (truth_.particle_contact) {
    // The normal channel also carries the substrate contact's deflection:
    // only the push's share goes into u (the probe's own is along e_n alone).
    sensed = on_sample(zeta_lateral_read, zeta_z_read - probe_.truth().deflection_m);
    const Vector3d F = p.forces.force_on_tip_N;
    exact = Vector2d(F.x() * d - F.y() * e_l);
  }
  reading_.position_m = {truth_.tip_m.x(), truth_.tip_m.y(), probe_.reading().stage_measured_m - z0_measured_m_};
  reading_.force_N = {sensed.x(), sensed.y(), k_c * zeta_z_read};
  reading_.normal_V = normal.output_V;
  reading_.lateral_V = lateral.output_V;
  reading_.saturated = normal.saturated || lateral.saturated;
  truth_.force_N = Vector3d(exact.x(), exact.y(), k_c * zeta_z);
}

}  // namespace telenano::haptics
