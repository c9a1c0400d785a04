#include "haptics/link/link_types.hpp"

#include <arpa/inet.h>

#include "physics/core/error.hpp"

namespace telenano::link {

const char* scheme_name(Scheme scheme) {
  switch (scheme) {
    case Scheme::none: return "none";
    case Scheme::wave: return "wave";
    case Scheme::tdpa: return "tdpa";
    case Scheme::model_mediated: return "model-mediated";
  }
  return "?";
}

const char* scheme_names() { return "none|wave|tdpa|model-mediated"; }

Scheme parse_scheme(const std::string& text) {
  for (int i = 0; i < kSchemeCount; ++i)
    if (text == scheme_name(static_cast<Scheme>(i))) return static_cast<Scheme>(i);
  throw InputError("--scheme: '" + text + "' is not a scheme (expected " + scheme_names() + ")");
}

double wave_impedance_slave_N_s_per_m(const SchemeParams& p) {
  return p.wave_impedance_N_s_per_m / (p.alpha_f * p.alpha_p);
}

HostPort parse_host_port(const std::string& text, const std::string& what, bool allow_zero) {
  const auto colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size())
    throw InputError(what + ": '" + text + "' is not HOST:PORT");
  HostPort hp;
  hp.host = text.substr(0, colon);
  if (hp.host.size() > 2 && hp.host.front() == '[' && hp.host.back() == ']') hp.host = hp.host.substr(1, hp.host.size() - 2);
  const std::string port = text.substr(colon + 1);
  long value = -1;
  if (port.size() <= 5 && port.find_first_not_of("0123456789") == std::string::npos) value = std::stol(port);
  if (value < (allow_zero ? 0 : 1) || value > 65535)
    throw InputError(what + ": port '" + port + "' is not in [" + (allow_zero ? "0" : "1") + ", 65535]");
  hp.port = static_cast<int>(value);
  return hp;
}

bool is_loopback_host(const std::string& host) {
  if (host == "localhost" || host == "::1") return true;
  in_addr a{};
  if (inet_pton(AF_INET, host.c_str(), &a) == 1) return (ntohl(a.s_addr) >> 24) == 127;
  return false;
}

json::Value counters_json(const LinkCounters& c, bool with_emulator) {
  json::Value o;
  o["received"] = c.received;
  o["accepted"] = c.accepted;
  o["malformed"] = c.malformed;
  o["unauthenticated"] = c.unauthenticated;
  o["wrong_session"] = c.wrong_session;
  o["stale"] = c.stale;
  o["overflow"] = c.overflow;
  o["sent"] = c.sent;
  o["bytes_sent"] = c.bytes_sent;
  o["bytes_received"] = c.bytes_received;
  if (with_emulator) o["emulator_lost"] = c.emulator_lost;
  return o;
}

}  // namespace telenano::link
