// `telenano replay FILE [-o OUT.csv]`: read a session recording of the app
// (haptics/session/recording.hpp) headless: its signals as CSV (every loop tick, the
// exact recorded values) and a JSON summary of the session on stdout.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>

#include "app/cli/cli_args.hpp"
#include "app/cli/commands.hpp"
#include "haptics/control/safety.hpp"
#include "haptics/session/recording.hpp"
#include "physics/core/error.hpp"
#include "physics/core/file_write.hpp"
#include "physics/core/utf8.hpp"

namespace telenano::app {

namespace {

// The most particles any frame of a pushing session holds (0: tele-touch).
std::size_t particle_count(const haptics::Recording& rec) {
  std::size_t n = 0;
  for (const auto& f : rec.particle_frames) n = std::max(n, f.particles.size());
  return n;
}

// Every tick; a pushing session's ticks also give each particle's last
// recorded state (p<i>_x_m, p<i>_y_m, p<i>_angle_rad, p<i>_state, forces),
// a 3-DOF session's its axes (axes_<column>, empty on a tick without them).
void write_samples_csv(const std::string& path, const haptics::Recording& rec) {
  core::OutputFile file(path);
  std::ostream& out = file.stream();
  const auto& columns = haptics::sample_columns();
  const auto& fields = haptics::particle_fields();
  const std::size_t particles = particle_count(rec);
  const bool axes = !rec.axes_frames.empty();
  for (std::size_t c = 0; c < columns.size(); ++c) out << (c ? "," : "") << columns[c];
  for (std::size_t i = 0; i < particles; ++i)
    for (const char* f : fields) out << ",p" << i << '_' << f;
  if (axes)
    for (const char* a : haptics::axis_columns()) out << ",axes_" << a;
  out << '\n';
  std::size_t frame = 0, axes_frame = 0;
  const haptics::ParticleFrame* current = nullptr;
  for (std::size_t k = 0; k < rec.samples.size(); ++k) {
    const auto& r = rec.samples[k];
    for (std::size_t c = 0; c < columns.size(); ++c) out << (c ? "," : "") << json::format_number(haptics::sample_value(r, c));
    while (frame < rec.particle_frames.size() && rec.particle_frames[frame].sample_index <= k)
      current = &rec.particle_frames[frame++];
    for (std::size_t i = 0; i < particles; ++i) {
      const bool has = current && i < current->particles.size();
      const haptics::RecordedParticle& p = has ? current->particles[i] : haptics::RecordedParticle{};
      for (std::size_t f = 0; f < fields.size(); ++f)
        out << ',' << (has ? json::format_number(haptics::particle_value(p, f)) : "");
    }
    if (axes) {
      while (axes_frame < rec.axes_frames.size() && rec.axes_frames[axes_frame].sample_index < k) ++axes_frame;
      const bool has = axes_frame < rec.axes_frames.size() && rec.axes_frames[axes_frame].sample_index == k;
      for (std::size_t c = 0; c < haptics::kAxisColumnCount; ++c)
        out << ',' << (has ? json::format_number(haptics::axis_value(rec.axes_frames[axes_frame].axes, c)) : "");
    }
    out << '\n';
  }
  file.commit();
}

void write_events_jsonl(const std::string& path, const haptics::Recording& rec) {
  core::OutputFile file(path);
  for (const auto& e : rec.events) {
    json::Value line = e.data;
    line["t_s"] = e.t_s;
    file.stream() << line.dump() << '\n';
  }
  file.commit();
}

json::Value summary(const std::string& path, const haptics::Recording& rec) {
  json::Value out;
  out["file"] = path;
  for (const char* key : {"format", "version", "created_utc", "mode", "preset", "controller", "rate_hz", "end", "scheme"})
    if (const json::Value* v = rec.header.find(key)) out[key] = *v;
  out["samples"] = static_cast<unsigned long long>(rec.samples.size());
  out["particles"] = static_cast<unsigned long long>(particle_count(rec));
  out["particle_frames"] = static_cast<unsigned long long>(rec.particle_frames.size());
  if (!rec.axes_frames.empty()) out["axes_frames"] = static_cast<unsigned long long>(rec.axes_frames.size());
  out["events"] = static_cast<unsigned long long>(rec.events.size());
  out["complete"] = rec.complete();
  out["tail"] = rec.tail;
  out["lost_bytes"] = static_cast<unsigned long long>(rec.lost_bytes);
  json::Array lost;
  for (const auto& l : rec.lost) lost.emplace_back(l);
  out["lost"] = std::move(lost);
  out["file_bytes"] = static_cast<unsigned long long>(rec.file_bytes);
  out["valid_bytes"] = static_cast<unsigned long long>(rec.valid_bytes);
  if (!rec.samples.empty()) {
    const double t0 = rec.samples.front().t_s, t1 = rec.samples.back().t_s;
    out["t_start_s"] = t0;
    out["t_end_s"] = t1;
    out["duration_s"] = t1 - t0;
    if (rec.samples.size() > 1 && t1 > t0) out["measured_rate_hz"] = double(rec.samples.size() - 1) / (t1 - t0);
    // Contact and forces.
    std::size_t contact_ticks = 0, contact_events = 0;
    double first_contact = NAN, max_F_m = 0, min_F_s = 0, max_F_s = 0;
    bool previous = false;
    std::vector<unsigned long long> fault_ticks(haptics::kFaultKinds, 0);
    for (const auto& r : rec.samples) {
      if (r.contact) {
        ++contact_ticks;
        if (!previous) ++contact_events;
        if (std::isnan(first_contact)) first_contact = r.t_s;
      }
      previous = r.contact;
      max_F_m = std::max(max_F_m, std::abs(r.master_F_N));
      min_F_s = std::min(min_F_s, r.slave_F_N);
      max_F_s = std::max(max_F_s, r.slave_F_N);
      for (std::size_t k = 0; k < haptics::kFaultKinds; ++k)
        if (r.fault & (1u << k)) ++fault_ticks[k];
    }
    out["contact_ticks"] = static_cast<unsigned long long>(contact_ticks);
    out["contact_events"] = static_cast<unsigned long long>(contact_events);
    out["first_contact_s"] = std::isnan(first_contact) ? json::Value(nullptr) : json::Value(first_contact);
    out["max_abs_F_m_N"] = max_F_m;
    out["min_F_s_N"] = min_F_s;
    out["max_F_s_N"] = max_F_s;
    json::Value faults;
    // The loop's faults always; the slave's only when a hardware slave had one.
    for (std::size_t k = 0; k < haptics::kFaultKinds; ++k)
      if (k < haptics::kLoopFaultKinds || fault_ticks[k] > 0) faults[haptics::fault_name(k)] = fault_ticks[k];
    out["fault_ticks"] = faults;
    // Across the network link: the age of the other end's data per sample.
    std::vector<double> delays;
    for (const auto& r : rec.samples)
      if (r.link_delay_s > 0) delays.push_back(r.link_delay_s);
    if (!delays.empty()) {
      std::sort(delays.begin(), delays.end());
      json::Value d;
      d["median"] = delays[delays.size() / 2];
      d["max"] = delays.back();
      d["samples"] = static_cast<unsigned long long>(delays.size());
      out["link_delay_s"] = d;
    }
  }
  std::map<std::string, unsigned long long> kinds;
  for (const auto& e : rec.events)
    if (const json::Value* k = e.data.find("kind"); k && k->is_string()) ++kinds[k->as_string()];
  json::Value event_kinds = json::Object{};
  for (const auto& [k, n] : kinds) event_kinds[k] = n;
  out["event_kinds"] = event_kinds;
  return out;
}

}  // namespace

int cmd_replay(const Argv& argv) {
  Args args("telenano replay", "FILE [-o OUT.csv] [--events OUT.jsonl]",
            "Replay a session recording of the app (telenano gui: Record) headless. Prints a JSON summary\n"
            "(samples, events, duration, contact events, faults, whether the file ends cleanly) and with -o\n"
            "writes every recorded loop tick as CSV, the exact recorded values, columns:\n"
            "t_s,x_m_m,F_m_N,x_s_m,F_s_N,alpha_p_x_m_m,alpha_f_F_s_N,tau_m_N,fault,x_mr_m,gap_m,deflection_V,\n"
            "surface_height_m,tip_x_m,tip_y_m,stage_z_m,compute_s,contact,link_delay_s. Recordings of a link\n"
            "session (teleop --record at the master, slave-serve --record-dir at the slave; docs/network.md)\n"
            "replay the same way, with \"end\", \"scheme\" and \"link_delay_s\" (median, max) in the summary.\n"
            "A pushing session (mode push, assemble) adds per particle p<i>_x_m,p<i>_y_m,p<i>_angle_rad,\n"
            "p<i>_state (0 free, 1 pushed, 2 sliding, 3 rolling),p<i>_F_x_N,p<i>_F_y_N. A 3-DOF session\n"
            "(mode push-3d) holds z in the columns above and adds every axis as axes_x_m_m,axes_y_m_m,\n"
            "axes_z_m_m,axes_F_m_x_N,...,axes_F_s_z_N,axes_tau_m_x_N,...,axes_lateral_V,axes_zeta_lateral_m\n"
            "(teleop --scenario push-3d's names; \"axes_frames\" counts them).\n"
            "A recording cut short (the app was\n"
            "killed) replays up to its last complete record; \"tail\" says what was left out. A damaged record\n"
            "inside is skipped (the next good one found by its framing and checksum): \"lost\" lists the\n"
            "stretches, \"lost_bytes\" their size. \"complete\" is true only for a file closed by the app\n"
            "with nothing lost.");
  args.positional("FILE", "recording (.tnrec) written by the app")
      .output("OUT.csv", "write the loop signals as CSV")
      .option("--events", "OUT.jsonl", "write the UI events, one JSON object a line (with t_s)");
  if (!args.parse(argv)) return 0;
  const std::string path = args.positional_at(0);
  const haptics::Recording rec = haptics::read_recording(path);
  json::Value out = summary(path, rec);
  if (auto csv = args.opt_str("--output")) {
    write_samples_csv(*csv, rec);
    out["output"] = *csv;
  }
  if (auto events = args.opt_str("--events")) {
    write_events_jsonl(*events, rec);
    out["events_output"] = *events;
  }
  if (!rec.tail.empty() || !rec.lost.empty())
    std::cerr << "telenano replay: warning: " << core::printable(path) << ": "
              << (rec.lost.empty() ? "" : std::to_string(rec.lost_bytes) + " damaged bytes skipped (\"lost\")")
              << (rec.lost.empty() || rec.tail.empty() ? "" : "; ") << core::printable(rec.tail) << "\n";
  std::cout << out.dump() << "\n";
  return 0;
}

}  // namespace telenano::app
