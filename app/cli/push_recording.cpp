// A simulated push as a session recording (app/cli/push_recording.hpp).
#include "app/cli/push_recording.hpp"

#include <cmath>

#include "haptics/session/recording.hpp"

namespace telenano::app {

namespace {

haptics::RecordedParticleState state_of(const physics::PushSample& s) {
  if (s.substrate_slipping) return haptics::RecordedParticleState::sliding;
  if (s.rolling_slipping) return haptics::RecordedParticleState::rolling;
  return haptics::RecordedParticleState::pushed;
}

}  // namespace

void write_push_recording(const std::string& path, const physics::PushModel& model,
                          const std::vector<physics::PushSample>& history, const PushRecordingMeta& meta) {
  json::Value header;
  header["mode"] = "push";
  header["preset"] = meta.preset;
  header["push_direction_deg"] = model.params.pushing.direction_deg;
  header["distance_m"] = meta.distance_m;
  haptics::RecordingWriter writer(path, header);
  // The sample plane: the push along d, the simulator's +l beside it, the
  // stage (e_s) along -d.
  const physics::Vec2 d = physics::push_direction_on_sample(model.frame.direction_rad);
  const physics::Vec2 side = physics::push_lateral_on_sample(d);
  const double S = model.params.electronics.sensitivity_m_per_V;
  std::vector<haptics::RecordedParticle> particle(1);
  for (const physics::PushSample& s : history) {
    haptics::TeleopRecord r{};
    r.t_s = s.time_s;
    r.slave_x_m = s.stage_m;  // stage travel along the push since contact
    r.slave_F_N = s.forces.tip_normal_N;
    r.deflection_V = S > 0 ? s.zeta_z_m / S : 0.0;
    const physics::Vec2 tip = s.stage_m * d;  // the tip over the sample, from the contact
    r.tip_x_m = tip.x(), r.tip_y_m = tip.y();
    r.contact = s.forces.tip_load_N > 0;
    writer.add_sample(r);
    haptics::RecordedParticle& p = particle[0];
    const physics::Vec2 at = s.pushed_m * d + s.particle_lateral_m * side;
    p.x_m = at.x(), p.y_m = at.y();
    p.angle_rad = s.theta_rad;
    p.state = state_of(s);
    // The tip's force on the particle (minus the force on the tip) in the plane.
    const physics::Vec3& f = s.forces.force_on_tip_N;
    const physics::Vec2 on_particle = f.x() * d - f.y() * side;
    p.F_x_N = on_particle.x(), p.F_y_N = on_particle.y();
    writer.add_particles(particle);
  }
  writer.close();
}

struct PushSessionRecorder::Impl {
  haptics::RecordingWriter writer;
  std::vector<haptics::RecordedParticle> particles;
  Impl(const std::string& path, const json::Value& meta) : writer(path, meta) {}
};

PushSessionRecorder::PushSessionRecorder(const std::string& path, const json::Value& meta)
    : impl_(std::make_unique<Impl>(path, meta)) {}
PushSessionRecorder::~PushSessionRecorder() = default;

void PushSessionRecorder::add(double t_s, const Eigen::Vector2d& tip, double tip_height_m, double deflection_V,
                              const std::vector<SessionParticle>& particles, int pushing) {
  haptics::TeleopRecord r{};
  r.t_s = t_s;
  r.gap_m = tip_height_m;
  r.deflection_V = deflection_V;
  r.tip_x_m = tip.x(), r.tip_y_m = tip.y();
  r.contact = pushing >= 0;
  impl_->writer.add_sample(r);
  impl_->particles.resize(particles.size());
  for (std::size_t i = 0; i < particles.size(); ++i) {
    haptics::RecordedParticle& p = impl_->particles[i];
    p = haptics::RecordedParticle{};
    p.x_m = particles[i].center_m.x(), p.y_m = particles[i].center_m.y();
    p.state = int(i) == pushing ? haptics::RecordedParticleState::pushed : haptics::RecordedParticleState::free;
  }
  impl_->writer.add_particles(impl_->particles);
  impl_->writer.flush();
}

void PushSessionRecorder::event(double t_s, const json::Value& e) { impl_->writer.add_event(t_s, e); }

void PushSessionRecorder::close() { impl_->writer.close(); }

}  // namespace telenano::app
