// telenano rig-sim's server (haptics/rigsim) and the Nanonis slave against
// it, over loopback: the document's examples on the wire, the protocol's
// error for what it does not implement, several clients, and every fault
// the slave must survive (garbage, a late reply, a dropped connection, a
// reply out of order, a malformed one, a NaN, the controller's error, the
// server killed): each latched with its bit and followed by a withdraw.
// Every wait is bounded (a few seconds at most).
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "haptics/nanonis/client.hpp"
#include "haptics/nanonis/functions.hpp"
#include "haptics/nanonis/protocol.hpp"
#include "haptics/nanonis/scan.hpp"
#include "haptics/nanonis/tcp.hpp"
#include "haptics/rigsim/rig_sim_server.hpp"
#include "haptics/slaves/nanonis_slave.hpp"
#include "haptics/slaves/procedures.hpp"
#include "physics/core/error.hpp"
#include "physics/params/params.hpp"

namespace telenano::rigsim {
namespace {

namespace fn = nanonis::fn;
using namespace std::chrono_literals;

physics::Params params() { return physics::load_params(std::string(TELENANO_SOURCE_DIR) + "/assets/params/thesis-6.7.1.json"); }
haptics::RigConfig nanonis_rig() {
  const std::string path = std::string(TELENANO_SOURCE_DIR) + "/assets/rigs/nanonis.json";
  return haptics::rig_from_json(json::parse_file(path), path);
}

struct Rig {
  explicit Rig(RigSimFault fault = {}) : p(params()), afm(p, afm_options()), server(afm, options(fault)) { server.start(); }
  ~Rig() { server.stop(); }
  static VirtualAfmOptions afm_options() {
    VirtualAfmOptions o;
    o.gap_m = 1e-6;
    o.scan = core::HeightMap(32, 16, 8e-6, 4e-6);
    for (int r = 0; r < 16; ++r)
      for (int c = 0; c < 32; ++c) o.scan.at(c, r) = 1e-9 * r;  // rises down the rows
    o.x0_m = o.y0_m = 2e-6;
    return o;
  }
  static RigSimOptions options(RigSimFault fault) {
    RigSimOptions o;
    o.fault = fault;
    return o;
  }
  haptics::NanonisSlaveOptions slave_options() const {
    haptics::NanonisSlaveOptions o;
    o.port = server.port();
    o.model_params = &p;
    o.model.initial_gap_m = 1e-6;
    return o;
  }
  physics::Params p;
  VirtualAfm afm;
  RigSimServer server;
};

// One raw exchange: the request's bytes out, the response's header and body back.
std::pair<nanonis::ResponseHeader, std::vector<std::uint8_t>> round_trip(nanonis::TcpStream& s,
                                                                        const std::vector<std::uint8_t>& request) {
  s.send_all(request.data(), request.size(), 2.0);
  std::array<std::uint8_t, nanonis::kHeaderSize> h{};
  s.recv_exact(h.data(), h.size(), 2.0);
  const auto header = nanonis::decode_response_header(h);
  std::vector<std::uint8_t> body(static_cast<std::size_t>(header.body_size));
  s.recv_exact(body.data(), body.size(), 2.0);
  return {header, body};
}

TEST(RigSim, TheDocumentsExamplesOnTheWire) {
  Rig rig;
  auto s = nanonis::TcpStream::connect("127.0.0.1", rig.server.port(), 2.0);
  // Fast Follow-Me so that the example's wait-for-the-end returns soon.
  nanonis::Writer speed;
  fn::FolMeSpeed{1e-3f, 1}.write(speed);
  round_trip(s, nanonis::encode_request("FolMe.SpeedSet", speed.data()));
  // The document's FolMe.XYPosSet request, byte for byte (X 10 nm, Y 15 nm, wait).
  const auto set = round_trip(s, nanonis::from_hex("466F 6C4D 652E 5859 506F 7353 6574 0000 0000 0000 0000 0000 0000 0000 "
                                                 "0000 0000 0000 0014 0001 0000 3E45 798E E230 8C3A 3E50 1B2B 29A4 692B 0000 0001"));
  EXPECT_EQ(set.first.command, "FolMe.XYPosSet");
  EXPECT_EQ(nanonis::to_hex(set.second), "0000 0000 0000 0000");  // body size 8: no error, empty description
  std::this_thread::sleep_for(100ms);  // the stage settles (25 ms, Fig. 3.17)
  // The document's FolMe.XYPosGet request: 24 bytes of body back.
  const auto get = round_trip(s, nanonis::from_hex("466F 6C4D 652E 5859 506F 7347 6574 0000 0000 0000 0000 0000 0000 0000 "
                                                 "0000 0000 0000 0004 0001 0000 0000 0001"));
  EXPECT_EQ(get.first.command, "FolMe.XYPosGet");
  ASSERT_EQ(get.second.size(), 24u);
  nanonis::Reader r(get.second);
  const auto xy = fn::FolMeXYPosGet::Returns::read(r);
  // The LVDTs read 10 nm steps with 20 nm p-p noise.
  EXPECT_NEAR(xy.x_m, 10e-9, 30e-9);
  EXPECT_NEAR(xy.y_m, 15e-9, 30e-9);
  EXPECT_FALSE(nanonis::read_error(r).error);
}

TEST(RigSim, OtherFunctionsGetTheProtocolsErrorAndTheConnectionLives) {
  Rig rig;
  nanonis::Client c("127.0.0.1", rig.server.port(), 2.0);
  const auto body = c.call_raw("Bias.Get", {});
  nanonis::Reader r(body);
  const auto e = nanonis::read_error(r);
  EXPECT_TRUE(e.error);
  EXPECT_NE(e.description.find("Bias.Get"), std::string::npos);
  EXPECT_NE(e.description.find("not implemented"), std::string::npos);
  // Still answering on the same connection.
  EXPECT_EQ(c.call<fn::SignalsNamesGet>({}).names.size(), 128u);
  // Arguments that do not fit the function: an error, not a crash.
  const auto bad = c.call_raw(fn::ZPosSet::name, {0x01, 0x02});
  nanonis::Reader rb(bad);
  EXPECT_TRUE(nanonis::read_error(rb).error);
  EXPECT_THROW(c.call<fn::ZCtrlOnOffSet>({7}), nanonis::ControllerError);  // status is 0 or 1
}

TEST(RigSim, ZPosSetNeedsTheZControllerOff) {
  Rig rig;
  nanonis::Client c("127.0.0.1", rig.server.port(), 2.0);
  c.call<fn::ZCtrlOnOffSet>({1});
  try {
    c.call<fn::ZPosSet>({1e-7f});
    FAIL() << "accepted with the controller on";
  } catch (const nanonis::ControllerError& e) {
    EXPECT_NE(std::string(e.what()).find("the Z-controller must be switched OFF"), std::string::npos) << e.what();
  }
  c.call<fn::ZCtrlOnOffSet>({0});
  EXPECT_NO_THROW(c.call<fn::ZPosSet>({1e-7f}));
  std::this_thread::sleep_for(60ms);
  EXPECT_NEAR(c.call<fn::ZPosGet>({}).value, 1e-7, 30e-9);
  const auto limits = c.call<fn::ZCtrlLimitsGet>({});
  EXPECT_FLOAT_EQ(limits.high_m, 50e-6f);
  EXPECT_FLOAT_EQ(limits.low_m, -50e-6f);
}

TEST(RigSim, ServesSeveralClientsAtOnce) {
  Rig rig;
  std::atomic<int> answered{0};
  std::vector<std::thread> clients;
  for (int k = 0; k < 3; ++k)
    clients.emplace_back([&] {
      nanonis::Client c("127.0.0.1", rig.server.port(), 2.0);
      for (int i = 0; i < 50; ++i)
        if (c.call<fn::SignalsValsGet>({{VirtualAfm::kZ, VirtualAfm::kDeflection}, 0}).values.size() == 2) ++answered;
    });
  for (auto& t : clients) t.join();
  EXPECT_EQ(answered.load(), 150);
  EXPECT_GE(rig.server.connections(), 3u);
}

TEST(RigSim, TheScanOpensLikeAFile) {
  Rig rig;
  const nanonis::ScanFrame s = nanonis::grab_scan("127.0.0.1", rig.server.port());
  EXPECT_EQ(s.rows, 16);
  EXPECT_EQ(s.columns, 32);
  EXPECT_FLOAT_EQ(static_cast<float>(s.width_m), 8e-6f);
  EXPECT_FLOAT_EQ(s.data[std::size_t(5) * 32 + 3], 5e-9f);  // row 5 is the sixth line
  EXPECT_EQ(s.channel_name, "Z");
}

TEST(NanonisSlave, OpensWithTheZControllerOffApproachesAndBacksOffOnClose) {
  Rig rig;
  {
    nanonis::Client c("127.0.0.1", rig.server.port(), 2.0);
    c.call<fn::ZCtrlOnOffSet>({1});
  }
  const haptics::RigConfig r = nanonis_rig();
  {
    haptics::NanonisSlave slave(r, rig.slave_options());
    EXPECT_FALSE(rig.afm.z_controller_on());
    haptics::ProcedureClock clock(slave);
    const haptics::ApproachResult a = haptics::approach_surface(slave, clock, r.approach, r.limits, 0.3e-6);
    // The tip started 1 um above the surface (slave z = -Z = 0 there).
    EXPECT_NEAR(a.contact_z_m, 1e-6, 40e-9);
    EXPECT_NEAR(a.final_z_m, a.contact_z_m - 0.3e-6, 40e-9);
    const haptics::SlaveStatus st = slave.status();
    EXPECT_GT(st.io_rate_hz, 200);  // the link thread's pace is 1 kHz
    EXPECT_GT(st.latency_p50_s, 0);
    EXPECT_LT(st.latency_p50_s, 0.01);
    EXPECT_EQ(st.faults, 0u);
  }
  // close(): backed off by the retreat distance (2 um) from where it was
  // (0.3 um above the contact at Z = -1 um), the stage settling.
  std::this_thread::sleep_for(100ms);
  EXPECT_NEAR(rig.afm.z_m(), -1e-6 + 0.3e-6 + 2e-6, 60e-9);
}

// A slave meets a misbehaving server: the fault latched with its bit, every
// sample says so, and the tip is withdrawn.
void expect_fault(FaultKind kind, std::uint32_t bits) {
  RigSimFault fault;
  fault.kind = kind;
  fault.after_requests = 60;  // the opening's requests and a few dozen of the link's
  fault.delay_s = 0.4;        // late: beyond the 0.1 s reply timeout
  Rig rig(fault);
  haptics::NanonisSlave slave(nanonis_rig(), rig.slave_options());
  const auto start = std::chrono::steady_clock::now();
  while (!slave.read().fault && std::chrono::steady_clock::now() - start < 3s) {
    slave.advance(0, 1e-3);
    std::this_thread::sleep_for(1ms);
  }
  ASSERT_TRUE(slave.read().fault) << "no fault within 3 s";
  const haptics::SlaveStatus st = slave.status();
  EXPECT_TRUE(st.faults & bits) << st.faults << " " << st.fault_message;
  EXPECT_FALSE(st.fault_message.empty());
  // The withdraw went out (the server carried it out even where its reply was spoilt).
  const auto t0 = std::chrono::steady_clock::now();
  while (rig.afm.z_m() < rig.afm.z_high_m() - 50e-9 && std::chrono::steady_clock::now() - t0 < 3s)
    std::this_thread::sleep_for(5ms);
  EXPECT_NEAR(rig.afm.z_m(), rig.afm.z_high_m(), 0.1e-6) << st.fault_message;
  // The loop's commands are ignored now.
  slave.command_z(5e-6);
  EXPECT_TRUE(slave.read().fault);
}

TEST(NanonisSlaveFaults, Garbage) { expect_fault(FaultKind::garbage, haptics::kSlaveFaultMalformed | haptics::kSlaveFaultOutOfOrder); }
TEST(NanonisSlaveFaults, LateReply) { expect_fault(FaultKind::late, haptics::kSlaveFaultReplyLate); }
TEST(NanonisSlaveFaults, DroppedConnection) { expect_fault(FaultKind::drop, haptics::kSlaveFaultLinkLost); }
TEST(NanonisSlaveFaults, ReplyOutOfOrder) { expect_fault(FaultKind::out_of_order, haptics::kSlaveFaultOutOfOrder); }
TEST(NanonisSlaveFaults, MalformedReply) { expect_fault(FaultKind::malformed, haptics::kSlaveFaultMalformed); }
TEST(NanonisSlaveFaults, NaN) { expect_fault(FaultKind::nan, haptics::kSlaveFaultNonFinite); }
TEST(NanonisSlaveFaults, ControllerError) { expect_fault(FaultKind::error, haptics::kSlaveFaultDevice); }

TEST(NanonisSlaveFaults, ServerKilledMidRun) {
  auto rig = std::make_unique<Rig>();
  haptics::NanonisSlave slave(nanonis_rig(), rig->slave_options());
  std::this_thread::sleep_for(50ms);
  EXPECT_FALSE(slave.read().fault);
  rig.reset();  // the server goes away with its connections
  const auto start = std::chrono::steady_clock::now();
  while (!slave.read().fault && std::chrono::steady_clock::now() - start < 3s) {
    slave.advance(0, 1e-3);
    std::this_thread::sleep_for(1ms);
  }
  ASSERT_TRUE(slave.read().fault);
  EXPECT_TRUE(slave.status().faults & haptics::kSlaveFaultLinkLost) << slave.status().fault_message;
  // The withdraw could not go out: the status says so.
  const auto t0 = std::chrono::steady_clock::now();
  while (slave.status().fault_message.find("withdraw failed") == std::string::npos &&
         std::chrono::steady_clock::now() - t0 < 3s)
    std::this_thread::sleep_for(5ms);
  EXPECT_NE(slave.status().fault_message.find("the withdraw failed"), std::string::npos) << slave.status().fault_message;
}

TEST(NanonisSlaveFaults, TheLoopsRetreatWithdraws) {
  Rig rig;
  haptics::NanonisSlave slave(nanonis_rig(), rig.slave_options());
  slave.retreat();
  EXPECT_TRUE(slave.read().fault || slave.status().faults & haptics::kSlaveFaultLoop);
  const auto t0 = std::chrono::steady_clock::now();
  while (rig.afm.z_m() < rig.afm.z_high_m() - 50e-9 && std::chrono::steady_clock::now() - t0 < 3s)
    std::this_thread::sleep_for(5ms);
  EXPECT_NEAR(rig.afm.z_m(), rig.afm.z_high_m(), 0.1e-6);
}

TEST(NanonisSlave, NoServerIsOneClearLine) {
  haptics::NanonisSlaveOptions o;
  const physics::Params p = params();
  o.port = 1;  // nothing listens there
  o.model_params = &p;
  o.connect_timeout_s = 0.5;
  try {
    haptics::NanonisSlave slave(nanonis_rig(), o);
    FAIL() << "connected";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("nanonis://127.0.0.1:1"), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
  }
}

}  // namespace
}  // namespace telenano::rigsim
