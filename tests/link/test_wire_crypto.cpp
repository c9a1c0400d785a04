// The link's datagrams and their cryptography: the wire format round-trips
// and refuses what is malformed; the AEAD opens only what was sealed under
// its key, unaltered; HKDF separates sessions and directions; the key file
// is checked; the receiver counts and drops every kind of bad input once.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <string>

#include "haptics/link/crypto.hpp"
#include "haptics/link/datagram.hpp"
#include "haptics/link/wire.hpp"
#include "physics/core/error.hpp"

namespace tl = telenano::link;

namespace {

tl::SlaveStream some_slave_stream() {
  tl::SlaveStream s;
  s.z_m = 50.25e-6, s.deflection_V = -0.125, s.force_N = -3.3e-8, s.z_target_m = 50.3e-6;
  s.wave_V = 1.5e-4, s.wave_E_J = 2e-9, s.energy_in_J = 7e-13;
  s.est_surface_z_m = 50.6e-6, s.est_stiffness_N_per_m = 7.9, s.est_adhesion_N = 3e-8;
  s.gap_m = 1e-9, s.surface_height_m = 2e-9, s.tip_x_m = 1e-6, s.tip_y_m = -1e-6, s.stage_z_m = 50.2e-6;
  s.x_m = 12.5e-6, s.y_m = -3.25e-6;
  s.faults = 5, s.flags = 0x12;
  return s;
}

std::string scratch_file(const std::string& name) { return "/tmp/telenano-test-link-" + std::to_string(::getpid()) + "-" + name; }

}  // namespace

TEST(LinkWire, PayloadsRoundTripBitExactly) {
  std::uint8_t buf[tl::kMaxDatagramBytes];
  const tl::SlaveStream s = some_slave_stream();
  ASSERT_EQ(tl::encode(s, buf), tl::kSlaveStreamBytes);
  tl::SlaveStream back;
  ASSERT_TRUE(tl::decode(buf, tl::kSlaveStreamBytes, back));
  EXPECT_EQ(std::memcmp(&back.z_m, &s.z_m, sizeof(double)), 0);
  EXPECT_EQ(back.force_N, s.force_N);
  EXPECT_EQ(back.est_adhesion_N, s.est_adhesion_N);
  EXPECT_EQ(back.x_m, s.x_m);
  EXPECT_EQ(back.y_m, s.y_m);
  EXPECT_EQ(back.faults, 5u);
  EXPECT_EQ(back.flags, 0x12u);

  tl::MasterStream m;
  m.z_command_m = 1e-6, m.wave_U = -2.5, m.felt_F_N = 1.25, m.flags = tl::kMasterFlagXY;
  ASSERT_EQ(tl::encode(m, buf), tl::kMasterStreamBytes);
  tl::MasterStream mb;
  ASSERT_TRUE(tl::decode(buf, tl::kMasterStreamBytes, mb));
  EXPECT_EQ(mb.wave_U, -2.5);
  EXPECT_EQ(mb.flags, tl::kMasterFlagXY);

  tl::DatagramHeader h;
  h.type = tl::DatagramType::slave_stream, h.session = 77, h.seq = 1ull << 40, h.t_send_s = 12.5, h.t_echo_s = 12.25;
  h.hold_s = 0.001;
  ASSERT_EQ(tl::encode_header(h, buf), tl::kHeaderBytes);
  tl::DatagramHeader hb;
  ASSERT_TRUE(tl::decode_header(buf, tl::kHeaderBytes, hb));
  EXPECT_EQ(hb.seq, 1ull << 40);
  EXPECT_EQ(hb.session, 77u);
  EXPECT_EQ(hb.t_echo_s, 12.25);
}

TEST(LinkWire, DecodersRefuseWrongSizesMagicTypesAndNonFiniteValues) {
  std::uint8_t buf[tl::kMaxDatagramBytes];
  tl::SlaveStream s = some_slave_stream(), out;
  tl::encode(s, buf);
  EXPECT_FALSE(tl::decode(buf, tl::kSlaveStreamBytes - 1, out));
  EXPECT_FALSE(tl::decode(buf, tl::kSlaveStreamBytes + 1, out));
  s.force_N = std::numeric_limits<double>::quiet_NaN();
  tl::encode(s, buf);
  EXPECT_FALSE(tl::decode(buf, tl::kSlaveStreamBytes, out));
  s.force_N = std::numeric_limits<double>::infinity();
  tl::encode(s, buf);
  EXPECT_FALSE(tl::decode(buf, tl::kSlaveStreamBytes, out));

  tl::DatagramHeader h, hb;
  tl::encode_header(h, buf);
  buf[0] ^= 1;  // magic
  EXPECT_FALSE(tl::decode_header(buf, tl::kHeaderBytes, hb));
  tl::encode_header(h, buf);
  buf[4] = 1;  // version (1: before the slave stream's lateral reading)
  EXPECT_FALSE(tl::decode_header(buf, tl::kHeaderBytes, hb));
  tl::encode_header(h, buf);
  buf[5] = 9;  // type
  EXPECT_FALSE(tl::decode_header(buf, tl::kHeaderBytes, hb));
  tl::encode_header(h, buf);
  EXPECT_FALSE(tl::decode_header(buf, tl::kHeaderBytes - 1, hb));
}

TEST(LinkCrypto, SealedOpensOnlyUnalteredUnderItsKeyAndNonce) {
  tl::Key key, other;
  tl::random_bytes(key.bytes.data(), key.bytes.size());
  tl::random_bytes(other.bytes.data(), other.bytes.size());
  tl::Aead seal(key), open(key), wrong(other);
  const std::uint8_t ad[4] = {1, 2, 3, 4};
  std::uint8_t plain[40], sealed[40 + tl::kAeadTagBytes], back[40];
  for (int i = 0; i < 40; ++i) plain[i] = static_cast<std::uint8_t>(i * 7);
  ASSERT_TRUE(seal.seal(9, ad, 4, plain, 40, sealed));
  EXPECT_NE(std::memcmp(sealed, plain, 40), 0) << "the payload is encrypted, not only signed";
  ASSERT_TRUE(open.open(9, ad, 4, sealed, 40, back));
  EXPECT_EQ(std::memcmp(back, plain, 40), 0);
  EXPECT_FALSE(open.open(10, ad, 4, sealed, 40, back)) << "another nonce";
  EXPECT_FALSE(wrong.open(9, ad, 4, sealed, 40, back)) << "another key";
  const std::uint8_t ad2[4] = {1, 2, 3, 5};
  EXPECT_FALSE(open.open(9, ad2, 4, sealed, 40, back)) << "altered associated data (the header)";
  for (int byte : {0, 39, 40, 55}) {
    sealed[byte] ^= 0x80;
    EXPECT_FALSE(open.open(9, ad, 4, sealed, 40, back)) << "flipped bit in byte " << byte;
    sealed[byte] ^= 0x80;
  }
}

TEST(LinkCrypto, SessionKeysDifferPerSessionAndDirection) {
  const tl::Key psk = tl::loopback_key();
  std::uint8_t c1[32] = {1}, s1[32] = {2}, s2[32] = {3};
  const tl::SessionKeys a = tl::derive_session_keys(psk, c1, s1), a2 = tl::derive_session_keys(psk, c1, s1);
  const tl::SessionKeys b = tl::derive_session_keys(psk, c1, s2);
  EXPECT_TRUE(a.master_to_slave == a2.master_to_slave) << "deterministic";
  EXPECT_FALSE(a.master_to_slave == b.master_to_slave) << "a fresh server nonce gives a fresh session";
  EXPECT_FALSE(a.master_to_slave == a.slave_to_master);
  EXPECT_FALSE(a.client_to_server == a.server_to_client);
  EXPECT_FALSE(a.master_to_slave == a.client_to_server);
  tl::Key psk2 = psk;
  psk2.bytes[0] ^= 1;
  EXPECT_FALSE(tl::derive_session_keys(psk2, c1, s1).master_to_slave == a.master_to_slave);
}

TEST(LinkCrypto, KeyFileIsCheckedForFormAndPermissions) {
  const std::string path = scratch_file("key");
  {
    std::ofstream out(path);
    out << "00112233445566778899aabbccddeeff00112233445566778899AABBCCDDEEFF\n";
  }
  ::chmod(path.c_str(), 0600);
  const tl::Key k = tl::load_key_file(path);
  EXPECT_EQ(k.bytes[0], 0x00);
  EXPECT_EQ(k.bytes[9], 0x99);
  EXPECT_EQ(k.bytes[31], 0xff);
  ::chmod(path.c_str(), 0644);
  EXPECT_THROW(tl::load_key_file(path), telenano::FileError) << "readable by others";
  {
    std::ofstream out(path);
    out << "0011zz\n";
  }
  ::chmod(path.c_str(), 0600);
  EXPECT_THROW(tl::load_key_file(path), telenano::FileError) << "not 64 hex digits";
  ::unlink(path.c_str());
  EXPECT_THROW(tl::load_key_file(path), telenano::FileError) << "missing";
}

TEST(LinkReceiver, CountsAndDropsEveryKindOfBadDatagramOnce) {
  tl::Key key, other;
  tl::random_bytes(key.bytes.data(), 32);
  tl::random_bytes(other.bytes.data(), 32);
  tl::DatagramSender sender(key, 5), intruder(other, 5), old_session(key, 4);
  tl::DatagramReceiver receiver(key, 5);
  std::uint8_t payload[tl::kMaxDatagramBytes], d1[tl::kMaxDatagramBytes], d2[tl::kMaxDatagramBytes];
  const std::size_t n = tl::encode(some_slave_stream(), payload);
  tl::DatagramHeader h;
  h.type = tl::DatagramType::slave_stream;
  const std::size_t s1 = sender.seal(h, payload, n, d1), s2 = sender.seal(h, payload, n, d2);
  ASSERT_GT(s1, 0u);
  tl::Received r;
  EXPECT_TRUE(receiver.receive(d1, s1, r));
  EXPECT_EQ(r.slave.est_stiffness_N_per_m, 7.9);
  EXPECT_TRUE(receiver.receive(d2, s2, r));
  EXPECT_FALSE(receiver.receive(d1, s1, r)) << "replayed";
  EXPECT_FALSE(receiver.receive(d2, s2, r)) << "duplicate";
  std::uint8_t x[tl::kMaxDatagramBytes];
  const std::size_t sx = intruder.seal(h, payload, n, x);
  EXPECT_FALSE(receiver.receive(x, sx, r)) << "wrong key";
  const std::size_t so = old_session.seal(h, payload, n, x);
  EXPECT_FALSE(receiver.receive(x, so, r)) << "another session";
  std::uint8_t garbage[100];
  for (int i = 0; i < 100; ++i) garbage[i] = static_cast<std::uint8_t>(i * 31 + 7);
  EXPECT_FALSE(receiver.receive(garbage, 100, r)) << "garbage";
  EXPECT_FALSE(receiver.receive(d1, s1 - 1, r)) << "truncated";
  const tl::LinkCounters& c = receiver.counters();
  EXPECT_EQ(c.received, 8u);
  EXPECT_EQ(c.accepted, 2u);
  EXPECT_EQ(c.stale, 2u);
  EXPECT_EQ(c.unauthenticated, 1u);
  EXPECT_EQ(c.wrong_session, 1u);
  EXPECT_EQ(c.malformed, 2u);
  EXPECT_EQ(c.accepted + c.rejected(), c.received) << "every datagram counted exactly once";
}
