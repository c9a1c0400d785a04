// The socket link on loopback, in one process: a SlaveServer on its
// threads, a NetSlave master driven tick by tick, observers, and an
// attacker with its own sockets: wrong key, replayed, altered and garbage
// datagrams, a flood - each counted and dropped while the session goes on
// unharmed (no dead link, the slave following the master). Every test is
// bounded (a second or two of real time, loopback only).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <deque>
#include <thread>

#include "haptics/link/datagram.hpp"
#include "haptics/link/net_slave.hpp"
#include "haptics/link/observer_client.hpp"
#include "haptics/link/slave_server.hpp"
#include "haptics/link/sockets.hpp"
#include "haptics/session/scenarios.hpp"
#include "haptics/slaves/nano_simulator_slave.hpp"
#include "physics/core/error.hpp"
#include "physics/core/seeded_random.hpp"

namespace tl = telenano::link;
namespace th = telenano::haptics;
using namespace std::chrono_literals;

namespace {

telenano::physics::Params touch_si_params() {
  return telenano::physics::load_params(std::string(TELENANO_SOURCE_DIR) + "/assets/params/thesis-6.7.1.json");
}

// A server of the touch-si simulator on 127.0.0.1, running on its own thread.
class Server {
 public:
  explicit Server(const tl::Key& key = tl::loopback_key(), int max_observers = 8) : params_(touch_si_params()) {
    tl::SlaveServerConfig c;
    c.listen = {"127.0.0.1", 0};
    c.key = key;
    c.max_observers = max_observers;
    c.observer_rate_hz = 100;
    c.open_slave = [this](const telenano::json::Value&) {
      const th::ScenarioSetup setup = th::scenario_setup("touch-si");
      return std::make_unique<th::NanoSimulatorSlave>(params_, th::scenario_slave_options(setup, params_, surface_));
    };
    c.report = [this](const telenano::json::Value& s) {
      std::lock_guard<std::mutex> lock(mutex_);
      summaries_.push_back(s);
    };
    server_ = std::make_unique<tl::SlaveServer>(c);
    thread_ = std::thread([this] { server_->run(stop_); });
  }
  ~Server() {
    stop_ = true;
    thread_.join();
  }
  tl::HostPort address() const { return {"127.0.0.1", server_->tcp_port()}; }
  tl::SlaveServer& server() { return *server_; }
  // The summary of session n, waiting up to 3 s for it.
  telenano::json::Value summary(std::size_t n) {
    for (int i = 0; i < 300; ++i) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (summaries_.size() > n) return summaries_[n];
      }
      std::this_thread::sleep_for(10ms);
    }
    return {};
  }

 private:
  telenano::physics::Params params_;
  telenano::core::HeightMap surface_;
  std::unique_ptr<tl::SlaveServer> server_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
  std::mutex mutex_;
  std::vector<telenano::json::Value> summaries_;
};

tl::NetSlaveConfig master_config(const tl::HostPort& server, const tl::Key& key = tl::loopback_key()) {
  tl::NetSlaveConfig c;
  c.server = server;
  c.key = key;
  c.scheme.scheme = tl::Scheme::none;
  c.scheme.alpha_p = 4e-3, c.scheme.alpha_f = 2e6;
  return c;
}

// Drives the master like a 1 kHz loop for `seconds`, commanding a slow
// approach of `depth` from where the slave started; returns the largest
// gap between the slave's reference (as it reports it) and the command the
// master sent a round trip before.
struct DriveResult {
  double max_lag_m = 0;
  double final_reference_m = 0, final_command_m = 0;
};
DriveResult drive(tl::NetSlave& slave, double seconds, double depth_m) {
  DriveResult r;
  const double z0 = slave.read().z_m;
  const auto start = std::chrono::steady_clock::now();
  auto next = start;
  std::deque<double> sent;
  for (int i = 0; i < int(seconds * 1000); ++i) {
    const double z = z0 + depth_m * std::min(1.0, i / (seconds * 1000 * 0.8));
    slave.command_z(z);
    slave.advance(i * 1e-3, 1e-3);
    sent.push_back(z);
    if (sent.size() > 50) sent.pop_front();
    r.final_command_m = z;
    next += 1ms;
    std::this_thread::sleep_until(next);
  }
  std::this_thread::sleep_for(50ms);
  slave.advance(seconds, 1e-3);
  r.final_reference_m = slave.read().z_m;
  return r;
}

}  // namespace

TEST(LinkSockets, SessionOverLoopbackFollowsTheMasterAndEndsWithTheRetreat) {
  Server server;
  tl::NetSlave master(master_config(server.address()));
  EXPECT_FALSE(master.specs().simulated) << "over the link the loop runs on the wall clock";
  const DriveResult d = drive(master, 1.0, 0.3e-6);  // 0.3 um toward the sample: still 0.3 um above it
  // The slave's stage follows the command (closed-loop stage: 10 nm sensor steps, 20 nm noise).
  EXPECT_NEAR(d.final_reference_m, d.final_command_m, 40e-9);
  EXPECT_EQ(master.stats().dead_ticks, 0u);
  EXPECT_GT(master.stats().slave_datagrams, 800u) << "about one per ms";
  EXPECT_LT(master.stats().max_rtt_s, 0.05) << "loopback";
  master.close();
  const telenano::json::Value s = server.summary(0);
  ASSERT_TRUE(s.is_object());
  EXPECT_EQ(s.find("end")->as_string(), "bye");
  ASSERT_EQ(s.find("faults")->as_array().size(), 1u);
  EXPECT_EQ(s.find("faults")->as_array()[0].as_string(), "ended") << "withdrawn after the session, nothing else";
  EXPECT_EQ(master.slave_summary().find("session")->as_number(), s.find("session")->as_number()) << "the master got it too";
}

TEST(LinkSockets, AWrongKeyIsRefusedAndCountedAndTheRightOneStillWorks) {
  tl::Key key;
  tl::random_bytes(key.bytes.data(), 32);
  Server server(key);
  tl::Key wrong = key;
  wrong.bytes[7] ^= 0x10;
  try {
    tl::NetSlave intruder(master_config(server.address(), wrong));
    FAIL() << "a master with another key was served";
  } catch (const telenano::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("wrong key"), std::string::npos) << e.what();
  }
  EXPECT_THROW(tl::ObserverClient(server.address(), wrong), telenano::InputError);
  EXPECT_EQ(server.server().refused_connections(), 2u);
  EXPECT_EQ(server.server().counters().unauthenticated, 2u) << "both set-up messages failed their tag";
  tl::NetSlave master(master_config(server.address(), key));
  drive(master, 0.3, 0.1e-6);
  EXPECT_EQ(master.stats().dead_ticks, 0u);
}

TEST(LinkSockets, ReplayedAlteredGarbageAndFloodedDatagramsAreDroppedAndTheSessionGoesOn) {
  Server server;
  // A relay between the master and the slave that also replays, duplicates
  // and alters what it forwards; and a flood from another socket.
  tl::UdpSocket relay({"127.0.0.1", 0}), flood({"127.0.0.1", 0});
  tl::NetSlaveConfig c = master_config(server.address());
  c.udp_via = {"127.0.0.1", relay.port()};
  tl::NetSlave master(c);
  const tl::SocketAddress to_slave = tl::resolve({"127.0.0.1", server.server().udp_port()});
  std::atomic<bool> stop{false};
  std::atomic<std::uint64_t> replayed{0}, altered{0}, flooded{0};
  std::thread relay_thread([&] {
    std::deque<std::vector<std::uint8_t>> seen;
    std::uint8_t b[1024];
    telenano::core::SeededRandom rng(4);
    while (!stop) {
      relay.wait(1e-3);
      for (long n; (n = relay.receive(b, sizeof b, nullptr)) >= 0;) {
        relay.send_to(to_slave, b, std::size_t(n));
        seen.emplace_back(b, b + n);
        if (seen.size() > 200) seen.pop_front();
        if (rng.uniform() < 0.2) {  // an old one again
          const auto& old = seen[std::size_t(rng.uniform() * double(seen.size() - 1))];
          relay.send_to(to_slave, old.data(), old.size()), ++replayed;
        }
        if (rng.uniform() < 0.1) {  // a flipped bit
          std::vector<std::uint8_t> x(b, b + n);
          x[std::size_t(rng.uniform() * double(n - 1))] ^= 0x04;
          relay.send_to(to_slave, x.data(), x.size()), ++altered;
        }
      }
    }
  });
  std::thread flood_thread([&] {
    telenano::core::SeededRandom rng(8);
    std::uint8_t g[128];
    while (!stop && flooded < 100000) {
      for (auto& x : g) x = static_cast<std::uint8_t>(rng.next_u64());
      if (flooded % 2) {  // well framed (another session), garbage payload
        tl::DatagramHeader h;
        h.type = tl::DatagramType::master_stream;
        h.seq = rng.next_u64() >> 1;
        h.session = 0;
        tl::encode_header(h, g);
      }
      flood.send_to(to_slave, g, flooded % 3 ? 128 : 37);
      ++flooded;
      if (flooded % 64 == 0) std::this_thread::sleep_for(100us);
    }
  });
  const DriveResult d = drive(master, 1.5, 0.3e-6);
  stop = true;
  relay_thread.join();
  flood_thread.join();
  master.close();
  EXPECT_GT(replayed.load(), 100u);
  EXPECT_GT(altered.load(), 50u);
  EXPECT_GT(flooded.load(), 10000u);
  // Unharmed: the link never went dead, the slave followed the master.
  EXPECT_EQ(master.stats().dead_ticks, 0u);
  EXPECT_NEAR(d.final_reference_m, d.final_command_m, 40e-9);
  const telenano::json::Value s = server.summary(0);
  ASSERT_TRUE(s.is_object());
  EXPECT_EQ(s.find("faults")->as_array().size(), 1u) << s.dump();
  const telenano::json::Value& g = *s.find("datagrams");
  auto count = [&](const char* k) { return static_cast<std::uint64_t>(g.find(k)->as_number()); };
  EXPECT_GE(count("stale"), replayed.load() * 9 / 10) << "replays (a few may have arrived before their original)";
  EXPECT_GE(count("unauthenticated"), altered.load() / 2) << "a flipped header bit is malformed or another session instead";
  EXPECT_GT(count("malformed") + count("wrong_session") + count("unauthenticated"), 5000u) << "the flood";
  EXPECT_EQ(count("accepted") + count("malformed") + count("unauthenticated") + count("wrong_session") + count("stale") +
                count("overflow"),
            count("received"))
      << "every datagram counted once";
}

TEST(LinkSockets, ObserversSeeTheSessionLiveCannotCommandAndASilentOneSlowsNothing) {
  Server server(tl::loopback_key(), 3);
  tl::ObserverClient a(server.address(), tl::loopback_key()), b(server.address(), tl::loopback_key());
  tl::ObserverClient silent(server.address(), tl::loopback_key());  // never reads its frames
  EXPECT_THROW(tl::ObserverClient(server.address(), tl::loopback_key()), telenano::InputError) << "beyond 3";
  tl::NetSlave master(master_config(server.address()));
  std::thread driver([&] { drive(master, 1.2, 0.3e-6); });
  std::this_thread::sleep_for(600ms);
  ASSERT_TRUE(a.poll(0.1));
  ASSERT_TRUE(b.poll(0.1));
  EXPECT_EQ(a.frame().master_connected, 1);
  EXPECT_NEAR(a.frame().alpha_p, 4e-3, 1e-12);
  const double t1 = a.frame().t_s;
  std::this_thread::sleep_for(200ms);
  ASSERT_TRUE(a.poll(0.1));
  EXPECT_GT(a.frame().t_s, t1 + 0.1) << "live";
  const telenano::json::Value answer = a.try_command("reset_faults");
  EXPECT_FALSE(answer.find("ok")->as_bool());
  EXPECT_EQ(answer.find("error")->as_string(), "observers cannot command");
  EXPECT_EQ(server.server().refused_commands(), 1u);
  driver.join();
  EXPECT_EQ(master.stats().dead_ticks, 0u);
  master.close();
  const telenano::json::Value s = server.summary(0);
  ASSERT_TRUE(s.is_object());
  EXPECT_LT(s.find("loop")->find("deadline_misses")->as_number(), 0.05 * s.find("loop")->find("ticks")->as_number());
  EXPECT_GT(a.frames(), 20u);
  EXPECT_EQ(a.counters().rejected(), 0u);
}
