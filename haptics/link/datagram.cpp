#include "haptics/link/datagram.hpp"

namespace telenano::link {

std::size_t seal_datagram(Aead& aead, const DatagramHeader& header, const std::uint8_t* payload, std::size_t n,
                          std::uint8_t* out) noexcept {
  if (kHeaderBytes + n + kAeadTagBytes > kMaxDatagramBytes) return 0;
  encode_header(header, out);
  if (!aead.seal(header.seq, out, kHeaderBytes, payload, n, out + kHeaderBytes)) return 0;
  return kHeaderBytes + n + kAeadTagBytes;
}

bool decode_payload(const DatagramHeader& h, const std::uint8_t* payload, std::size_t n, Received& out) noexcept {
  out.header = h;
  switch (h.type) {
    case DatagramType::master_stream: return decode(payload, n, out.master);
    case DatagramType::slave_stream: return decode(payload, n, out.slave);
    case DatagramType::observer_frame: return decode(payload, n, out.frame);
    case DatagramType::heartbeat: return n == 0;
  }
  return false;
}

bool DatagramReceiver::receive(const std::uint8_t* in, std::size_t size, Received& out) noexcept {
  ++counters_.received;
  counters_.bytes_received += size;
  DatagramHeader h;
  if (size > kMaxDatagramBytes || !decode_header(in, size, h) ||
      size != kHeaderBytes + payload_bytes(h.type) + kAeadTagBytes) {
    ++counters_.malformed;
    return false;
  }
  if (h.session != session_) {
    ++counters_.wrong_session;
    return false;
  }
  std::uint8_t plain[kMaxDatagramBytes];
  const std::size_t n = payload_bytes(h.type);
  if (!aead_.open(h.seq, in, kHeaderBytes, in + kHeaderBytes, n, plain)) {
    ++counters_.unauthenticated;
    return false;
  }
  // Authentic: now the sequence number can be trusted.
  if (h.seq <= newest_seq_) {
    ++counters_.stale;
    return false;
  }
  if (!decode_payload(h, plain, n, out)) {
    ++counters_.malformed;
    return false;
  }
  newest_seq_ = h.seq;
  ++counters_.accepted;
  return true;
}

std::size_t DatagramSender::seal(DatagramHeader header, const std::uint8_t* payload, std::size_t n,
                                 std::uint8_t* out) noexcept {
  header.seq = ++seq_;
  header.session = session_;
  return seal_datagram(aead_, header, payload, n, out);
}

}  // namespace telenano::link
