#include "haptics/link/net_slave.hpp"

#include <arpa/inet.h>

#include <algorithm>

#include "haptics/link/session_setup.hpp"
#include "haptics/loop/realtime_thread.hpp"
#include "physics/core/error.hpp"

namespace telenano::link {

namespace {
// The UDP socket of the master: any port, on the family of the server's address.
HostPort any_address_like(const HostPort& server) {
  in6_addr six{};
  const bool v6 = server.host.find(':') != std::string::npos && inet_pton(AF_INET6, server.host.c_str(), &six) == 1;
  return HostPort{v6 ? "::" : (is_loopback_host(server.host) ? "127.0.0.1" : "0.0.0.0"), 0};
}
std::string where(const HostPort& hp) { return hp.host + ":" + std::to_string(hp.port); }
}  // namespace

NetSlave::NetSlave(const NetSlaveConfig& config) : config_(config), start_(std::chrono::steady_clock::now()) {
  connection_ = connect_to_server(config.server, config.key, Role::master, config.connect_timeout_s);
  udp_ = std::make_unique<UdpSocket>(any_address_like(config.server));
  SessionRequest request;
  request.scheme = config.scheme;
  request.heartbeat_s = config.heartbeat_s;
  request.dead_heartbeats = config.dead_heartbeats;
  request.udp_port = udp_->port();
  request.force_limit_N = config.force_limit_N;
  request.simulator = config.simulator;
  ControlChannel& channel = *connection_.channel;
  if (!channel.send_json(MessageType::setup, session_request_json(request)))
    throw InputError(where(config.server) + ": the session set-up could not be sent");
  MessageType type{};
  json::Value reply;
  try {
    if (!channel.receive_json(type, reply, config.connect_timeout_s + 10))
      throw InputError(where(config.server) + ": the slave closed the connection during the set-up (a wrong key?)");
  } catch (const InputError& e) {
    throw InputError(where(config.server) + ": " + e.what());
  }
  if (type == MessageType::error) {
    const json::Value* why = reply.find("error");
    throw InputError(where(config.server) + ": the slave refused the session: " +
                     (why && why->is_string() ? why->as_string() : std::string("no reason given")));
  }
  if (type != MessageType::setup_ok) throw InputError(where(config.server) + ": an unexpected answer to the set-up");
  setup_reply_ = reply;
  const SessionReply answer = parse_session_reply(reply);
  specs_ = answer.specs;
  specs_.name = answer.specs.name + " at " + where(config.server);
  specs_.simulated = false;  // it runs in real time over there: the loop runs on the wall clock

  master_ = std::make_unique<MasterEndpoint>(config.scheme, answer.specs, config.model, config.heartbeat_s,
                                             config.dead_heartbeats);
  master_->begin(answer.first, clock_s());
  z_command_m_ = answer.first.z_target_m;
  slave_udp_ = config.udp_via.port > 0 ? resolve(config.udp_via) : resolve(HostPort{config.server.host, connection_.udp_port});
  sender_ = std::make_unique<DatagramSender>(connection_.keys.master_to_slave, connection_.session);
  receiver_ = std::make_unique<DatagramReceiver>(connection_.keys.slave_to_master, connection_.session);
  if (config.emulator.enabled()) {
    to_slave_ = std::make_unique<LinkEmulator>(config.emulator, 0);
    to_master_ = std::make_unique<LinkEmulator>(config.emulator, 1);
  }
  inbound_ = std::make_unique<haptics::SpscQueue<Inbound, 1024>>();
  outbound_ = std::make_unique<haptics::SpscQueue<Outbound, 1024>>();
  link_ = std::thread([this] {
    haptics::request_fifo_scheduling(kLinkThreadPriority);  // under load too: heartbeats and datagrams on time
    link_main();
  });
}

NetSlave::~NetSlave() {
  try {
    close();
  } catch (...) {
  }
}

haptics::SlaveSample NetSlave::read() noexcept {
  haptics::SlaveSample s = master_->rendered();
  if (config_.every_slave_fault) s.fault = s.fault || master_->stats().slave_faults != 0 || master_->dead();
  return s;
}

double NetSlave::clock_s() const noexcept {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void NetSlave::advance(double, double dt_s) noexcept {
  // The link's own clock (shared with the link thread), not the loop's.
  const double now = clock_s();
  for (Inbound in; inbound_->pop(in);) master_->receive(in.datagram, in.t_s);
  Outbound out;
  master_->step(now, dt_s, z_command_m_, master_record_, out.stream, out.header);
  if (!outbound_->push(out)) outbound_overflow_.fetch_add(1, std::memory_order_relaxed);
  // The status figures: a round trip when a new one came, the datagrams, the time.
  const MasterEndpointStats& st = master_->stats();
  if (st.rtt_count != rtt_seen_ && st.rtt_s >= 0) round_trips_.push(st.rtt_s);
  rtt_seen_ = st.rtt_count;
  round_trips_.add_ios(st.slave_datagrams - datagrams_seen_);
  datagrams_seen_ = st.slave_datagrams;
  round_trips_.add_time(dt_s);
  dead_.store(master_->dead(), std::memory_order_release);
}

haptics::SlaveStatus NetSlave::status() const {
  haptics::SlaveStatus s;
  s.kind = "net";
  s.requests = round_trips_.ios();
  s.io_rate_hz = round_trips_.rate_hz();
  round_trips_.quantiles(s.latency_p50_s, s.latency_p99_s);
  if (dead_.load(std::memory_order_acquire)) {
    s.faults = haptics::kSlaveFaultLinkLost;
    s.fault_message = "the link is dead: no datagram from the slave for " + std::to_string(config_.dead_heartbeats) +
                      " heartbeat periods";
  }
  return s;
}

void NetSlave::link_main() {
  std::uint8_t payload[kMaxDatagramBytes], datagram[kMaxDatagramBytes], buffer[kMaxDatagramBytes];
  double last_send = -1;
  auto transmit = [&](const std::uint8_t* d, std::size_t n, double now) {
    if (to_slave_) {
      to_slave_->submit(now, d, n);
    } else if (udp_->send_to(slave_udp_, d, n)) {
      ++receiver_->counters().sent;
      receiver_->counters().bytes_sent += n;
    }
  };
  auto take = [&](const std::uint8_t* d, std::size_t n, double now) {
    Inbound in;
    if (!receiver_->receive(d, n, in.datagram)) return;
    in.t_s = now;
    if (!inbound_->push(in)) ++receiver_->counters().overflow;
  };
  while (!stop_.load(std::memory_order_acquire)) {
    const double now = clock_s();
    for (Outbound o; outbound_->pop(o);) {
      const std::size_t n = sender_->seal(o.header, payload, encode(o.stream, payload), datagram);
      if (n) transmit(datagram, n, now), last_send = now;
    }
    if (now - last_send >= config_.heartbeat_s) {
      DatagramHeader h;
      h.type = DatagramType::heartbeat;
      h.t_send_s = now;
      const std::size_t n = sender_->seal(h, nullptr, 0, datagram);
      if (n) transmit(datagram, n, now), last_send = now;
    }
    std::size_t n = 0;
    if (to_slave_)
      while (to_slave_->deliver(now, buffer, n))
        if (udp_->send_to(slave_udp_, buffer, n)) ++receiver_->counters().sent, receiver_->counters().bytes_sent += n;
    // At most 512 datagrams a pass: a flood cannot keep this thread from sending.
    for (int i = 0; i < 512; ++i) {
      SocketAddress from;
      const long k = udp_->receive(buffer, sizeof buffer, &from);
      if (k < 0) break;
      const std::size_t size = static_cast<std::size_t>(std::min<long>(k, long(kMaxDatagramBytes) + 1));
      if (to_master_ && size <= kMaxDatagramBytes)
        to_master_->submit(now, buffer, size);
      else
        take(buffer, size, now);
    }
    if (to_master_)
      while (to_master_->deliver(now, buffer, n)) take(buffer, n, now);
    {
      std::lock_guard<std::mutex> lock(counters_mutex_);
      counters_copy_ = receiver_->counters();
      if (to_slave_) counters_copy_.emulator_lost = to_slave_->lost() + to_master_->lost();
      counters_copy_.overflow += outbound_overflow_.load(std::memory_order_relaxed);
    }
    udp_->wait(2e-4);
  }
}

LinkCounters NetSlave::counters() const {
  std::lock_guard<std::mutex> lock(counters_mutex_);
  return counters_copy_;
}

void NetSlave::close() {
  if (closed_) return;
  closed_ = true;
  ControlChannel& channel = *connection_.channel;
  channel.send_json(MessageType::bye, json::Value(json::Object{}));
  // The slave answers with its summary once its retreat has completed.
  for (int i = 0; i < 4; ++i) {
    MessageType type{};
    json::Value body;
    try {
      if (!channel.receive_json(type, body, 2.0)) break;
    } catch (const InputError&) {
      break;
    }
    if (type == MessageType::status) {
      summary_ = body;
      break;
    }
  }
  stop_.store(true, std::memory_order_release);
  if (link_.joinable()) link_.join();
}

bool NetSlave::reset_faults() {
  json::Value c;
  c["kind"] = "reset_faults";
  ControlChannel& channel = *connection_.channel;
  if (!channel.send_json(MessageType::command, c)) return false;
  MessageType type{};
  json::Value body;
  if (!channel.receive_json(type, body, 2.0) || type != MessageType::reply) return false;
  const json::Value* ok = body.find("ok");
  return ok && ok->is_bool() && ok->as_bool();
}

std::string NetSlave::request_image() {
  json::Value r;
  r["what"] = "sample";
  ControlChannel& channel = *connection_.channel;
  if (!channel.send_json(MessageType::image_request, r)) return {};
  MessageType type{};
  std::string body;
  if (!channel.receive(type, body, 10.0) || type != MessageType::image) return {};
  return body;
}

std::string NetSlave::world_request(const json::Value& request, double timeout_s) {
  ControlChannel& channel = *connection_.channel;
  if (!channel.send_json(MessageType::world_request, request))
    throw InputError("the served world: the request could not be sent (the connection is gone)");
  // Until the answer starts to arrive the stream goes on at the loop's tick,
  // the last command held: the slave's end sees a live master (its dead-link
  // rule), and this end takes the slave's datagrams as they come (its own).
  constexpr double kTick_s = 1e-3;
  const double give_up_s = clock_s() + timeout_s;
  while (!channel.stream().readable(kTick_s)) {
    if (clock_s() > give_up_s)
      throw InputError("the served world did not answer within " + std::to_string(int(timeout_s)) + " s");
    advance(0, kTick_s);
  }
  MessageType type{};
  std::string body;
  if (!channel.receive(type, body, timeout_s))
    throw InputError("the served world's answer did not arrive whole within " + std::to_string(int(timeout_s)) + " s");
  if (type == MessageType::world) return body;
  if (type == MessageType::reply) {
    const json::Value r = json::parse(body, "the served world's reply");
    const json::Value* e = r.find("error");
    throw InputError("the served world refused: " + (e && e->is_string() ? e->as_string() : std::string("no reason")));
  }
  throw InputError("the served world answered with an unexpected message");
}

}  // namespace telenano::link
