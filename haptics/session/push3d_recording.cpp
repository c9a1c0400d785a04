#include "haptics/session/push3d_recording.hpp"

namespace telenano::haptics {

namespace {

json::Value triple(const std::array<double, 3>& v) {
  return json::Value(json::Array{json::Value(v[0]), json::Value(v[1]), json::Value(v[2])});
}

std::array<double, 3> triple_of(const json::Value* v) {
  std::array<double, 3> out{};
  if (v && v->is_array() && v->as_array().size() == 3)
    for (std::size_t k = 0; k < 3; ++k)
      if (v->as_array()[k].is_number()) out[k] = v->as_array()[k].as_number();
  return out;
}

double number_of(const json::Value* v) { return v && v->is_number() ? v->as_number() : 0.0; }
std::string string_of(const json::Value* v) { return v && v->is_string() ? v->as_string() : std::string(); }

}  // namespace

json::Value push3d_recording_header(const Push3dRecordingMeta& m) {
  json::Value meta;
  meta["mode"] = "push-3d";
  meta["end"] = m.end;
  meta["scenario"] = m.scenario;
  meta["preset"] = m.preset;
  meta["controller"] = m.controller;
  meta["sample_axis"] = "z";
  meta["particle_radius_m"] = m.particle_radius_m;
  meta["tip_radius_m"] = m.tip_radius_m;
  meta["alpha_p"] = triple(m.alpha_p);
  meta["alpha_f"] = triple(m.alpha_f);
  return meta;
}

void add_push3d_tick(RecordingWriter& writer, const Teleop3dRecord& r, const Push3dRecordingMeta& m) {
  TeleopRecord t{};
  t.t_s = r.t_s;
  t.master_x_m = r.master_x_m[2], t.master_F_N = r.master_F_N[2];
  t.slave_x_m = r.slave_x_m[2], t.slave_F_N = r.slave_F_N[2];
  t.alpha_p_master_x_m = m.alpha_p[2] * r.master_x_m[2], t.alpha_f_slave_F_N = m.alpha_f[2] * r.slave_F_N[2];
  t.master_tau_N = r.master_tau_N[2];
  t.fault = r.fault;
  t.master_x_ref_m = r.master_x_m[2];
  t.gap_m = r.tip_height_m;
  t.deflection_V = r.normal_V;
  t.tip_x_m = r.tip_x_m, t.tip_y_m = r.tip_y_m;
  t.compute_s = r.compute_s;
  t.stage_z_m = r.slave_x_m[2];
  t.contact = r.substrate_contact;
  writer.add_sample(t);
  RecordedAxes a;
  a.master_x_m = r.master_x_m, a.master_F_N = r.master_F_N, a.master_tau_N = r.master_tau_N;
  a.slave_x_m = r.slave_x_m, a.slave_F_N = r.slave_F_N;
  a.lateral_V = r.lateral_V, a.zeta_lateral_m = r.zeta_lateral_m;
  writer.add_axes(a);
  RecordedParticle p;
  p.x_m = r.particle_x_m, p.y_m = r.particle_y_m, p.angle_rad = r.particle_angle_rad;
  p.state = !r.particle_contact ? RecordedParticleState::free
            : r.particle_sliding ? RecordedParticleState::sliding
            : r.particle_rolling ? RecordedParticleState::rolling
                                 : RecordedParticleState::pushed;
  p.F_x_N = r.particle_contact ? r.slave_F_N[0] : 0.0;
  p.F_y_N = r.particle_contact ? r.slave_F_N[1] : 0.0;
  writer.add_particles({p});
}

bool is_push3d_recording(const Recording& recording) {
  return string_of(recording.header.find("mode")) == "push-3d";
}

Push3dRecordingMeta push3d_recording_meta(const Recording& recording) {
  const json::Value& h = recording.header;
  Push3dRecordingMeta m;
  m.scenario = string_of(h.find("scenario"));
  m.preset = string_of(h.find("preset"));
  m.controller = string_of(h.find("controller"));
  m.end = string_of(h.find("end"));
  m.alpha_p = triple_of(h.find("alpha_p"));
  m.alpha_f = triple_of(h.find("alpha_f"));
  m.particle_radius_m = number_of(h.find("particle_radius_m"));
  m.tip_radius_m = number_of(h.find("tip_radius_m"));
  return m;
}

std::vector<Teleop3dRecord> push3d_records(const Recording& rec) {
  std::vector<Teleop3dRecord> out(rec.samples.size());
  for (std::size_t k = 0; k < rec.samples.size(); ++k) {
    const TeleopRecord& s = rec.samples[k];
    Teleop3dRecord& r = out[k];
    r.t_s = s.t_s;
    r.master_x_m[2] = s.master_x_m, r.master_F_N[2] = s.master_F_N, r.master_tau_N[2] = s.master_tau_N;
    r.slave_x_m[2] = s.slave_x_m, r.slave_F_N[2] = s.slave_F_N;
    r.normal_V = s.deflection_V;
    r.tip_height_m = s.gap_m;
    r.tip_x_m = s.tip_x_m, r.tip_y_m = s.tip_y_m;
    r.substrate_contact = s.contact;
    r.compute_s = s.compute_s;
    r.fault = s.fault;
  }
  for (const AxesFrame& f : rec.axes_frames) {
    if (f.sample_index >= out.size()) continue;
    Teleop3dRecord& r = out[f.sample_index];
    const RecordedAxes& a = f.axes;
    r.master_x_m = a.master_x_m, r.master_F_N = a.master_F_N, r.master_tau_N = a.master_tau_N;
    r.slave_x_m = a.slave_x_m, r.slave_F_N = a.slave_F_N;
    r.lateral_V = a.lateral_V, r.zeta_lateral_m = a.zeta_lateral_m;
  }
  for (const ParticleFrame& f : rec.particle_frames) {
    if (f.sample_index >= out.size() || f.particles.empty()) continue;
    Teleop3dRecord& r = out[f.sample_index];
    const RecordedParticle& p = f.particles.front();
    r.particle_x_m = p.x_m, r.particle_y_m = p.y_m, r.particle_angle_rad = p.angle_rad;
    r.particle_contact = p.state != RecordedParticleState::free;
    r.particle_sliding = p.state == RecordedParticleState::sliding;
    r.particle_rolling = p.state == RecordedParticleState::rolling;
  }
  return out;
}

}  // namespace telenano::haptics
