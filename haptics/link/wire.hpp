// The link's datagrams (UDP, docs/network.md "Wire format"): a fixed header
// and one fixed-size payload per type, every field little-endian (integers)
// or IEEE-754 binary64 (reals), at fixed offsets. Encoding and decoding work
// on caller buffers, allocate nothing and never read past `size`; a decoder
// refuses a wrong size, magic, version or type, and any non-finite real.
//
// The header travels in clear as the AEAD's associated data (crypto.hpp);
// the payload is sealed. The clocks make the round trip measurable without
// synchronised clocks: t_send is the sender's clock, t_echo the newest
// sender clock it has seen from the other end and hold the time it has held
// it, so the receiver's round trip is now - t_echo - hold.
#pragma once

#include <cstddef>
#include <cstdint>

namespace telenano::link {

constexpr std::uint32_t kWireMagic = 0x314c4e54;  // "TNL1" little-endian
constexpr std::uint8_t kWireVersion = 2;  // 2: the slave stream carries the lateral reading
constexpr std::size_t kHeaderBytes = 44;
constexpr std::size_t kTagBytes = 16;
constexpr std::size_t kMaxDatagramBytes = 512;

enum class DatagramType : std::uint8_t {
  master_stream = 1,   // master -> slave, every master tick
  slave_stream = 2,    // slave -> master, every slave tick
  heartbeat = 3,       // either way when no stream datagram went out for a heartbeat period
  observer_frame = 4,  // slave -> each observer, at the observers' rate
};

struct DatagramHeader {
  DatagramType type = DatagramType::heartbeat;
  std::uint32_t session = 0;  // from the TCP set-up
  std::uint64_t seq = 0;      // strictly increasing per sender and session (the AEAD nonce)
  double t_send_s = 0;        // sender's clock
  double t_echo_s = -1;       // the newest sender clock seen from the other end (-1: none yet)
  double hold_s = 0;          // how long the sender held it before this send
};

// Master -> slave, every tick (slave units, the slave's frame).
struct MasterStream {
  double z_command_m = 0;        // the slave reference (none, tdpa, model-mediated; wave: drift reference)
  double x_m = 0, y_m = 0;       // lateral tip reference over the sample
  double wave_U = 0;             // wave: integral of the forward wave u [sqrt(J s)] (wave.hpp)
  double wave_E_J = 0;           // wave: integral of u^2, the energy sent [J]
  double energy_in_J = 0;        // tdpa: energy the master has put into the link [J]
  double master_x_m = 0;         // for records and observers: master position (from its start) [m]
  double master_F_N = 0;         // operator force [N]
  double felt_F_N = 0;           // the force rendered to the master, alpha_f F_shown [N]
  std::uint32_t flags = 0;       // kMasterFlagXY: x_m, y_m are meant
};
constexpr std::uint32_t kMasterFlagXY = 1u << 0;
constexpr std::size_t kMasterStreamBytes = 9 * 8 + 4;

// Slave -> master, every slave tick.
struct SlaveStream {
  double z_m = 0;                // stage position as its sensor reads it [m]
  double deflection_V = 0;
  double force_N = 0;            // k_c S V [N]
  double z_target_m = 0;         // the reference the slave applied (after its safety) [m]
  double wave_V = 0, wave_E_J = 0;   // wave: integral of the backward wave v, and of v^2 [J]
  double energy_in_J = 0;        // tdpa: energy the slave has put into the link [J]
  // Model-mediated: the slave's estimates of its environment.
  double est_surface_z_m = 0;    // stage z where the contact line's force is zero [m]
  double est_stiffness_N_per_m = 0;  // dF/dz in contact [N/m]
  double est_adhesion_N = 0;     // pull-off force (> 0) [N]
  // What a simulator knows (0 for hardware), for observers and records.
  double gap_m = 0, surface_height_m = 0, tip_x_m = 0, tip_y_m = 0, stage_z_m = 0;
  double x_m = 0, y_m = 0;       // lateral position as the stage sensors read it (version 2) [m]
  std::uint32_t faults = 0;      // kSlaveFlag* and the slave's latched fault bits
  std::uint32_t flags = 0;       // kSlaveFlag*
};
constexpr std::uint32_t kSlaveFlagSaturated = 1u << 0;   // deflection at the rail
constexpr std::uint32_t kSlaveFlagContact = 1u << 1;     // simulator truth
constexpr std::uint32_t kSlaveFlagSurface = 1u << 2;     // est_surface_z_m and est_stiffness are valid
constexpr std::uint32_t kSlaveFlagAdhesion = 1u << 3;    // est_adhesion_N is valid
constexpr std::uint32_t kSlaveFlagRetreating = 1u << 4;  // the slave is retreating / retreated after a fault
constexpr std::uint32_t kSlaveFlagForceLimit = 1u << 5;  // the slave's force limit acted this tick
constexpr std::size_t kSlaveStreamBytes = 17 * 8 + 2 * 4;

// Slave -> observers: the session as the views and plots show it.
struct ObserverFrame {
  double t_s = 0;                        // slave loop time [s]
  double master_x_m = 0, master_F_N = 0, felt_F_N = 0;  // from the newest master datagram
  double z_m = 0, z_target_m = 0, force_N = 0, deflection_V = 0;
  double gap_m = 0, surface_height_m = 0, tip_x_m = 0, tip_y_m = 0;
  double rtt_s = 0;                      // the slave's newest round trip to the master (-1: none)
  double alpha_p = 0, alpha_f = 0;
  std::uint64_t ticks = 0;               // slave loop ticks so far
  std::uint32_t faults = 0, flags = 0;   // as SlaveStream
  std::uint8_t scheme = 0;               // Scheme
  std::uint8_t master_connected = 0;     // a master session is live
};
constexpr std::size_t kObserverFrameBytes = 15 * 8 + 8 + 2 * 4 + 2;

// Header: returns kHeaderBytes. Decode: false unless magic, version and a
// known type, and finite clocks.
std::size_t encode_header(const DatagramHeader& h, std::uint8_t* out) noexcept;
bool decode_header(const std::uint8_t* in, std::size_t size, DatagramHeader& h) noexcept;

// Payloads: encode returns the byte count; decode needs exactly that many.
std::size_t encode(const MasterStream& m, std::uint8_t* out) noexcept;
std::size_t encode(const SlaveStream& s, std::uint8_t* out) noexcept;
std::size_t encode(const ObserverFrame& f, std::uint8_t* out) noexcept;
bool decode(const std::uint8_t* in, std::size_t size, MasterStream& m) noexcept;
bool decode(const std::uint8_t* in, std::size_t size, SlaveStream& s) noexcept;
bool decode(const std::uint8_t* in, std::size_t size, ObserverFrame& f) noexcept;
// The payload size of a type (0 for a heartbeat).
std::size_t payload_bytes(DatagramType type) noexcept;

}  // namespace telenano::link
