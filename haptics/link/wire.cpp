#include "haptics/link/wire.hpp"

#include <cmath>
#include <cstring>
#include <initializer_list>

namespace telenano::link {

namespace {

// Little-endian writer and reader over a caller buffer (sizes checked by the callers).
struct Put {
  std::uint8_t* p;
  std::size_t n = 0;
  void u8(std::uint8_t v) noexcept { p[n++] = v; }
  void u16(std::uint16_t v) noexcept {
    for (int i = 0; i < 2; ++i) p[n++] = static_cast<std::uint8_t>(v >> (8 * i));
  }
  void u32(std::uint32_t v) noexcept {
    for (int i = 0; i < 4; ++i) p[n++] = static_cast<std::uint8_t>(v >> (8 * i));
  }
  void u64(std::uint64_t v) noexcept {
    for (int i = 0; i < 8; ++i) p[n++] = static_cast<std::uint8_t>(v >> (8 * i));
  }
  void f64(double x) noexcept {
    std::uint64_t bits;
    std::memcpy(&bits, &x, sizeof bits);
    u64(bits);
  }
};

struct Get {
  const std::uint8_t* p;
  std::size_t n = 0;
  bool finite = true;  // false once a non-finite real was read
  std::uint8_t u8() noexcept { return p[n++]; }
  std::uint16_t u16() noexcept {
    std::uint16_t v = 0;
    for (int i = 0; i < 2; ++i) v = static_cast<std::uint16_t>(v | std::uint16_t(p[n++]) << (8 * i));
    return v;
  }
  std::uint32_t u32() noexcept {
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= std::uint32_t(p[n++]) << (8 * i);
    return v;
  }
  std::uint64_t u64() noexcept {
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= std::uint64_t(p[n++]) << (8 * i);
    return v;
  }
  double f64() noexcept {
    const std::uint64_t bits = u64();
    double x;
    std::memcpy(&x, &bits, sizeof x);
    finite = finite && std::isfinite(x);
    return x;
  }
};

}  // namespace

std::size_t payload_bytes(DatagramType type) noexcept {
  switch (type) {
    case DatagramType::master_stream: return kMasterStreamBytes;
    case DatagramType::slave_stream: return kSlaveStreamBytes;
    case DatagramType::heartbeat: return 0;
    case DatagramType::observer_frame: return kObserverFrameBytes;
  }
  return 0;
}

std::size_t encode_header(const DatagramHeader& h, std::uint8_t* out) noexcept {
  Put w{out};
  w.u32(kWireMagic);
  w.u8(kWireVersion);
  w.u8(static_cast<std::uint8_t>(h.type));
  w.u16(0);
  w.u32(h.session);
  w.u64(h.seq);
  w.f64(h.t_send_s);
  w.f64(h.t_echo_s);
  w.f64(h.hold_s);
  return w.n;
}

bool decode_header(const std::uint8_t* in, std::size_t size, DatagramHeader& h) noexcept {
  if (size < kHeaderBytes) return false;
  Get r{in};
  if (r.u32() != kWireMagic || r.u8() != kWireVersion) return false;
  const std::uint8_t type = r.u8();
  if (type < 1 || type > 4 || r.u16() != 0) return false;
  h.type = static_cast<DatagramType>(type);
  h.session = r.u32();
  h.seq = r.u64();
  h.t_send_s = r.f64();
  h.t_echo_s = r.f64();
  h.hold_s = r.f64();
  return r.finite;
}

std::size_t encode(const MasterStream& m, std::uint8_t* out) noexcept {
  Put w{out};
  for (double x : {m.z_command_m, m.x_m, m.y_m, m.wave_U, m.wave_E_J, m.energy_in_J, m.master_x_m, m.master_F_N,
                   m.felt_F_N})
    w.f64(x);
  w.u32(m.flags);
  return w.n;
}

bool decode(const std::uint8_t* in, std::size_t size, MasterStream& m) noexcept {
  if (size != kMasterStreamBytes) return false;
  Get r{in};
  MasterStream v;
  for (double* x : {&v.z_command_m, &v.x_m, &v.y_m, &v.wave_U, &v.wave_E_J, &v.energy_in_J, &v.master_x_m,
                    &v.master_F_N, &v.felt_F_N})
    *x = r.f64();
  v.flags = r.u32();
  if (!r.finite) return false;
  m = v;
  return true;
}

std::size_t encode(const SlaveStream& s, std::uint8_t* out) noexcept {
  Put w{out};
  for (double x : {s.z_m, s.deflection_V, s.force_N, s.z_target_m, s.wave_V, s.wave_E_J, s.energy_in_J,
                   s.est_surface_z_m, s.est_stiffness_N_per_m, s.est_adhesion_N, s.gap_m, s.surface_height_m,
                   s.tip_x_m, s.tip_y_m, s.stage_z_m, s.x_m, s.y_m})
    w.f64(x);
  w.u32(s.faults);
  w.u32(s.flags);
  return w.n;
}

bool decode(const std::uint8_t* in, std::size_t size, SlaveStream& s) noexcept {
  if (size != kSlaveStreamBytes) return false;
  Get r{in};
  SlaveStream v;
  for (double* x : {&v.z_m, &v.deflection_V, &v.force_N, &v.z_target_m, &v.wave_V, &v.wave_E_J, &v.energy_in_J,
                    &v.est_surface_z_m, &v.est_stiffness_N_per_m, &v.est_adhesion_N, &v.gap_m, &v.surface_height_m,
                    &v.tip_x_m, &v.tip_y_m, &v.stage_z_m, &v.x_m, &v.y_m})
    *x = r.f64();
  v.faults = r.u32();
  v.flags = r.u32();
  if (!r.finite) return false;
  s = v;
  return true;
}

std::size_t encode(const ObserverFrame& f, std::uint8_t* out) noexcept {
  Put w{out};
  for (double x : {f.t_s, f.master_x_m, f.master_F_N, f.felt_F_N, f.z_m, f.z_target_m, f.force_N, f.deflection_V,
                   f.gap_m, f.surface_height_m, f.tip_x_m, f.tip_y_m, f.rtt_s, f.alpha_p, f.alpha_f})
    w.f64(x);
  w.u64(f.ticks);
  w.u32(f.faults);
  w.u32(f.flags);
  w.u8(f.scheme);
  w.u8(f.master_connected);
  return w.n;
}

bool decode(const std::uint8_t* in, std::size_t size, ObserverFrame& f) noexcept {
  if (size != kObserverFrameBytes) return false;
  Get r{in};
  ObserverFrame v;
  for (double* x : {&v.t_s, &v.master_x_m, &v.master_F_N, &v.felt_F_N, &v.z_m, &v.z_target_m, &v.force_N,
                    &v.deflection_V, &v.gap_m, &v.surface_height_m, &v.tip_x_m, &v.tip_y_m, &v.rtt_s, &v.alpha_p,
                    &v.alpha_f})
    *x = r.f64();
  v.ticks = r.u64();
  v.faults = r.u32();
  v.flags = r.u32();
  v.scheme = r.u8();
  v.master_connected = r.u8();
  if (!r.finite || v.scheme >= 4 || v.master_connected > 1) return false;
  f = v;
  return true;
}

}  // namespace telenano::link
