#include "haptics/link/session_setup.hpp"

#include <cmath>

#include "physics/core/error.hpp"

namespace telenano::link {

namespace {
double number(const json::Value& o, const char* key, double min, double max) {
  const json::Value* v = o.find(key);
  if (!v || !v->is_number()) throw InputError(std::string("session set-up: '") + key + "' is missing or not a number");
  const double x = v->as_number();
  if (!(x >= min && x <= max))
    throw InputError(std::string("session set-up: '") + key + "' = " + json::format_number(x) + " is outside [" +
                     json::format_number(min) + ", " + json::format_number(max) + "]");
  return x;
}
std::string text(const json::Value& o, const char* key) {
  const json::Value* v = o.find(key);
  if (!v || !v->is_string()) throw InputError(std::string("session set-up: '") + key + "' is missing or not a string");
  return v->as_string();
}
}  // namespace

json::Value session_request_json(const SessionRequest& r) {
  json::Value o;
  o["scheme"] = scheme_name(r.scheme.scheme);
  o["alpha_p"] = r.scheme.alpha_p;
  o["alpha_f"] = r.scheme.alpha_f;
  o["wave_impedance_N_s_per_m"] = r.scheme.wave_impedance_N_s_per_m;
  o["model_update_time_s"] = r.scheme.model_update_time_s;
  o["model_max_surface_rate_m_per_s"] = r.scheme.model_max_surface_rate_m_per_s;
  o["heartbeat_s"] = r.heartbeat_s;
  o["dead_heartbeats"] = r.dead_heartbeats;
  o["udp_port"] = r.udp_port;
  o["force_limit_N"] = r.force_limit_N;
  o["simulator"] = r.simulator.is_object() ? r.simulator : json::Value(json::Object{});
  return o;
}

SessionRequest parse_session_request(const json::Value& b) {
  if (!b.is_object()) throw InputError("session set-up: not a JSON object");
  SessionRequest r;
  r.scheme.scheme = parse_scheme(text(b, "scheme"));
  r.scheme.alpha_p = number(b, "alpha_p", 1e-15, 1e15);
  r.scheme.alpha_f = number(b, "alpha_f", 1e-15, 1e15);
  r.scheme.wave_impedance_N_s_per_m = number(b, "wave_impedance_N_s_per_m", 1e-9, 1e9);
  r.scheme.model_update_time_s = number(b, "model_update_time_s", 1e-3, 100);
  r.scheme.model_max_surface_rate_m_per_s = number(b, "model_max_surface_rate_m_per_s", 0, 1);
  r.heartbeat_s = number(b, "heartbeat_s", 1e-3, 1);
  r.dead_heartbeats = static_cast<int>(number(b, "dead_heartbeats", 1, 100));
  r.udp_port = static_cast<int>(number(b, "udp_port", 1, 65535));
  r.force_limit_N = number(b, "force_limit_N", 0, 1);
  if (const json::Value* s = b.find("simulator"); s && s->is_object()) r.simulator = *s;
  return r;
}

json::Value session_reply_json(const SessionReply& r) {
  json::Value s;
  s["name"] = r.specs.name;
  s["kind"] = r.slave_kind;
  s["z_min_m"] = r.specs.z_min_m;
  s["z_max_m"] = r.specs.z_max_m;
  s["position_resolution_m"] = r.specs.position_resolution_m;
  s["k_c_N_per_m"] = r.specs.k_c_N_per_m;
  s["S_m_per_V"] = r.specs.S_m_per_V;
  s["deflection_limit_V"] = r.specs.deflection_limit_V;
  s["force_resolution_N"] = r.specs.force_resolution_N;
  s["simulated"] = r.specs.simulated;
  json::Value f;
  f["z_m"] = r.first.z_m;
  f["z_target_m"] = r.first.z_target_m;
  f["deflection_V"] = r.first.deflection_V;
  f["force_N"] = r.first.force_N;
  json::Value o;
  o["slave"] = s;
  o["first"] = f;
  o["force_limit_N"] = r.force_limit_N;
  return o;
}

SessionReply parse_session_reply(const json::Value& b) {
  SessionReply r;
  const json::Value* s = b.find("slave");
  const json::Value* f = b.find("first");
  if (!s || !s->is_object() || !f || !f->is_object()) throw InputError("session set-up: the slave's answer lacks 'slave' or 'first'");
  r.specs.name = text(*s, "name");
  r.slave_kind = text(*s, "kind");
  r.specs.z_min_m = number(*s, "z_min_m", -1, 1);
  r.specs.z_max_m = number(*s, "z_max_m", -1, 1);
  r.specs.position_resolution_m = number(*s, "position_resolution_m", 0, 1);
  r.specs.k_c_N_per_m = number(*s, "k_c_N_per_m", 0, 1e6);
  r.specs.S_m_per_V = number(*s, "S_m_per_V", 0, 1);
  r.specs.deflection_limit_V = number(*s, "deflection_limit_V", 0, 1e3);
  r.specs.force_resolution_N = number(*s, "force_resolution_N", 0, 1);
  const json::Value* sim = s->find("simulated");
  r.specs.simulated = sim && sim->is_bool() && sim->as_bool();
  r.first.z_m = number(*f, "z_m", -1, 1);
  r.first.z_target_m = number(*f, "z_target_m", -1, 1);
  r.first.deflection_V = number(*f, "deflection_V", -1e3, 1e3);
  r.first.force_N = number(*f, "force_N", -1, 1);
  r.force_limit_N = number(b, "force_limit_N", 0, 1);
  return r;
}

}  // namespace telenano::link
