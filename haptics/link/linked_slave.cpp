#include "haptics/link/linked_slave.hpp"

namespace telenano::link {

LinkedSlave::LinkedSlave(haptics::SlaveDevice& remote, const LinkedSlaveConfig& config)
    : remote_(remote),
      specs_(remote.specs()),
      master_(config.scheme, remote.specs(), config.model, config.safety.heartbeat_s, config.safety.dead_heartbeats),
      slave_(remote, config.scheme, config.safety),
      to_slave_(config.emulator, 0),
      to_master_(config.emulator, 1) {
  specs_.name = remote.specs().name + " over the in-process link";
  // The session starts with the slave where it is (the set-up's first stream).
  slave_.begin(0.0);
  SlaveStream first;
  const haptics::SlaveSample s = remote.read();
  first.z_m = first.z_target_m = s.z_m;
  first.force_N = s.force_N;
  first.deflection_V = s.deflection_V;
  master_.begin(first, 0.0);
  z_command_m_ = s.z_m;
}

void LinkedSlave::send(LinkEmulator& link, double t_s, DatagramHeader h, std::uint64_t& seq,
                       const std::uint8_t* payload, std::size_t n) noexcept {
  std::uint8_t buffer[kMaxDatagramBytes];
  h.seq = ++seq;
  encode_header(h, buffer);
  for (std::size_t i = 0; i < n; ++i) buffer[kHeaderBytes + i] = payload[i];
  bytes_ += kHeaderBytes + n + kAeadTagBytes;  // as the sealed datagram would be
  link.submit(t_s, buffer, kHeaderBytes + n);
}

bool LinkedSlave::take(LinkEmulator& link, double t_s, std::uint64_t& newest, Received& r) noexcept {
  std::uint8_t buffer[kMaxDatagramBytes];
  std::size_t n = 0;
  while (link.deliver(t_s, buffer, n)) {
    DatagramHeader h;
    if (!decode_header(buffer, n, h) || !decode_payload(h, buffer + kHeaderBytes, n - kHeaderBytes, r)) continue;
    if (h.seq <= newest) {  // as the socket receiver: only fresher than the newest
      ++stale_;
      continue;
    }
    newest = h.seq;
    return true;
  }
  return false;
}

void LinkedSlave::advance(double t_s, double dt_s) noexcept {
  std::uint8_t payload[kMaxDatagramBytes];
  Received r;
  // Master end: the controller's command goes out.
  MasterStream m;
  DatagramHeader h;
  master_.step(t_s, dt_s, z_command_m_, master_record_, m, h);
  send(to_slave_, t_s, h, seq_forward_, payload, encode(m, payload));
  // Slave end: what has arrived, then one slave tick.
  while (take(to_slave_, t_s, newest_forward_, r)) slave_.receive(r, t_s);
  SlaveStream s;
  slave_.tick(t_s, dt_s, s, h);
  send(to_master_, t_s, h, seq_backward_, payload, encode(s, payload));
  // Master end: what has come back, for the controller's next tick.
  while (take(to_master_, t_s, newest_backward_, r)) master_.receive(r, t_s);
  if (trace_ && trace_->count < trace_->capacity) {
    LinkedTick& k = trace_->ticks[trace_->count++];
    const haptics::SlaveTruth truth = remote_.truth();
    k.t_s = t_s;
    k.z_command_m = z_command_m_;
    k.z_reference_m = slave_.z_reference_m();
    k.stage_z_m = truth.stage_z_m;
    k.measured_force_N = s.force_N;
    k.true_force_N = truth.force_N;
    k.rendered_force_N = master_.rendered().force_N;
    k.rtt_s = master_.stats().rtt_s;
    k.contact = truth.contact;
    k.slave_faults = s.faults;
  }
}

}  // namespace telenano::link
