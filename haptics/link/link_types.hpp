// The network link's vocabulary (docs/network.md): the delay-robust schemes,
// their parameters, the link emulator's settings, HOST:PORT addresses and
// the link's counters. Plain data; no sockets here.
#pragma once

#include <cstdint>
#include <string>

#include "physics/core/json.hpp"

namespace telenano::link {

// The link threads' SCHED_FIFO priority (when permitted): below the haptic
// loop's 80, above every plain thread, so that a loaded machine delays
// neither a heartbeat nor the slave's stream past the dead-link rule.
constexpr int kLinkThreadPriority = 70;

// How the bilateral loop is closed across the link (docs/network.md, "Schemes").
enum class Scheme : std::uint8_t {
  none,            // the current controllers with the link's delay in the loop (undelayed baseline)
  wave,            // wave variables (Niemeyer & Slotine 1991, 2004): passive for any constant delay
  tdpa,            // time-domain passivity (Ryu, Artigas & Preusche 2007): passive for any delay
  model_mediated,  // model-mediated (Mitra & Niemeyer 2008): the master feels a local model
};
constexpr int kSchemeCount = 4;
const char* scheme_name(Scheme scheme);  // "none" | "wave" | "tdpa" | "model-mediated"
const char* scheme_names();              // "none|wave|tdpa|model-mediated"
// telenano::InputError naming the allowed values.
Scheme parse_scheme(const std::string& text);

// The schemes' parameters. Positions and forces cross the link in slave
// units (m, N); the scaling turns the master-side figures below into them,
// so the thesis' alpha_p, alpha_f hold for every scheme.
struct SchemeParams {
  Scheme scheme = Scheme::none;
  double alpha_p = 1, alpha_f = 1;  // the scaling of the session (Eq. 5.11)
  // Wave impedance b as the operator feels it: the damping of free motion
  // [N s/m at the master]; in slave units b / (alpha_f alpha_p).
  double wave_impedance_N_s_per_m = 2000;
  // Model-mediated: the time constant with which the local model takes up
  // the slave's estimates [s], and the fastest its surface may move
  // (slave units) [m/s].
  double model_update_time_s = 0.2;
  double model_max_surface_rate_m_per_s = 2e-6;
};

// Slave units per master-side impedance: b_s = b / (alpha_f alpha_p).
double wave_impedance_slave_N_s_per_m(const SchemeParams& params);

// The link emulator (master side, both directions): D one-way each way,
// +-J uniform jitter on D, P the loss per datagram per direction.
struct EmulatorConfig {
  double delay_s = 0, jitter_s = 0, loss = 0;
  std::uint64_t seed = 1;
  bool enabled() const { return delay_s > 0 || jitter_s > 0 || loss > 0; }
};

// How long either end of a session waits for the other's first datagram
// before the link is dead [s]; afterwards the heartbeat rule applies.
constexpr double kFirstDatagramTimeout_s = 3.0;

struct HostPort {
  std::string host;
  int port = 0;
};
// "HOST:PORT" (PORT 0..65535; 0 only where `allow_zero`). `what` names the
// option in the error (telenano::InputError).
HostPort parse_host_port(const std::string& text, const std::string& what, bool allow_zero = false);
// True for the loopback addresses (127.0.0.0/8, ::1, "localhost").
bool is_loopback_host(const std::string& host);

// What one end counts about the datagrams it received and sent. Every
// rejected datagram lands in exactly one of the reject counters.
struct LinkCounters {
  std::uint64_t received = 0;       // datagrams read from the socket
  std::uint64_t accepted = 0;       // authentic, fresh, well formed
  std::uint64_t malformed = 0;      // wrong size, magic, version, type or a non-finite value
  std::uint64_t unauthenticated = 0;// the AEAD tag did not verify (wrong key, altered, garbage)
  std::uint64_t wrong_session = 0;  // authentic framing of another session
  std::uint64_t stale = 0;          // sequence number at or below the newest accepted (replays, reordering)
  std::uint64_t overflow = 0;       // dropped because a bounded queue was full
  std::uint64_t sent = 0, bytes_sent = 0, bytes_received = 0;
  std::uint64_t emulator_lost = 0;  // dropped by the emulator's loss
  std::uint64_t rejected() const { return malformed + unauthenticated + wrong_session + stale + overflow; }
};

// The counters as JSON (the "datagrams" object of the summaries);
// `with_emulator` adds emulator_lost (the master's end, where the emulator runs).
json::Value counters_json(const LinkCounters& counters, bool with_emulator);

}  // namespace telenano::link
