#include "haptics/link/slave_server.hpp"

#include "haptics/link/served_world.hpp"

#include <poll.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "haptics/link/datagram.hpp"
#include "haptics/link/height_map_message.hpp"
#include "haptics/link/session_recorder.hpp"
#include "haptics/link/session_setup.hpp"
#include "haptics/loop/fixed_rate_loop.hpp"
#include "haptics/loop/spsc_queue.hpp"
#include "haptics/loop/triple_buffer.hpp"
#include "haptics/loop/realtime_thread.hpp"
#include "physics/core/error.hpp"

namespace telenano::link {

namespace {

struct Inbound {
  Received datagram;
  double t_s;
};
struct Outbound {
  DatagramHeader header;
  SlaveStream stream;
};
enum LoopCommandCode : int { kEnd = 1, kReset = 2 };

void add(LinkCounters& a, const LinkCounters& b) {
  a.received += b.received, a.accepted += b.accepted, a.malformed += b.malformed;
  a.unauthenticated += b.unauthenticated, a.wrong_session += b.wrong_session, a.stale += b.stale;
  a.overflow += b.overflow, a.sent += b.sent, a.bytes_sent += b.bytes_sent, a.bytes_received += b.bytes_received;
}

}  // namespace

// ---- The session: its slave, its end, its loop ---------------------------------------------------

struct Session;

class SessionLoop final : public haptics::LoopTarget {
 public:
  SessionLoop(Session& s, std::chrono::steady_clock::time_point start) : s_(s), start_(start) {}
  void tick(const haptics::TickContext& context) noexcept override;

 private:
  Session& s_;
  std::chrono::steady_clock::time_point start_;
};

struct Session {
  std::uint32_t id = 0;
  SessionKeys keys;
  SocketAddress master_udp;
  std::unique_ptr<ControlChannel> channel;  // null once the master's connection is gone
  std::unique_ptr<haptics::SlaveDevice> device;
  std::unique_ptr<SlaveEndpoint> endpoint;
  std::unique_ptr<DatagramReceiver> receiver;  // link thread
  std::unique_ptr<DatagramSender> sender;      // link thread
  haptics::SpscQueue<Inbound, 1024> inbound;
  haptics::SpscQueue<Outbound, 1024> outbound;
  haptics::SpscQueue<int, 16> commands;
  haptics::TripleBuffer<ObserverFrame> frames;
  std::atomic<bool> retreat_done{false};
  std::atomic<std::uint32_t> faults{0};
  std::atomic<std::uint64_t> inbound_overflow{0}, outbound_overflow{0};
  std::unique_ptr<SessionRecorder> recorder;  // the slave's record (null: not recording)
  std::unique_ptr<SessionLoop> target;
  std::unique_ptr<haptics::FixedRateLoop> loop;
  std::string end_reason;
  double started_s = 0;
  double retreat_time_s = 0;  // hold + ramp
};

void SessionLoop::tick(const haptics::TickContext& ctx) noexcept {
  const double now = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  SlaveEndpoint& e = *s_.endpoint;
  for (int c; s_.commands.pop(c);) {
    if (c == kEnd) e.end();
    if (c == kReset) e.reset_faults();
  }
  for (Inbound in; s_.inbound.pop(in);) e.receive(in.datagram, in.t_s);
  Outbound out;
  e.tick(now, std::clamp(ctx.dt_s, 0.0, 10 * ctx.period_s), out.stream, out.header);
  if (!s_.outbound.push(out)) s_.outbound_overflow.fetch_add(1, std::memory_order_relaxed);
  s_.frames.publish(e.frame(now));
  if (s_.recorder) s_.recorder->push(e.record(now));
  s_.faults.store(e.faults(), std::memory_order_release);
  const double since = e.stats().retreat_started_s;
  // A session ends once its retreat is done, for a dead link or its end;
  // other faults (a saturated deflection, a non-finite reading) stay
  // latched in a live session until the master resets them.
  const bool ending = (e.faults() & (kLinkFaultDead | kLinkFaultEnded)) != 0;
  if (ending && since >= 0 && now - since >= s_.retreat_time_s) s_.retreat_done.store(true, std::memory_order_release);
}

struct Observer {
  std::unique_ptr<ControlChannel> channel;
  SocketAddress udp;
  std::unique_ptr<DatagramSender> sender;
  std::uint64_t frames_sent = 0, frames_skipped = 0;
};

// ---- The server ------------------------------------------------------------------------------

struct SlaveServer::Impl {
  SlaveServer& owner;
  SlaveServerConfig config;
  TcpListener listener;
  std::unique_ptr<UdpSocket> udp_holder;
  UdpSocket& udp;
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();

  std::mutex session_mutex;  // the session pointer (control thread) vs its use (link thread)
  std::unique_ptr<Session> session;
  std::mutex observers_mutex;
  std::vector<std::unique_ptr<Observer>> observers;
  mutable std::mutex counters_mutex;
  LinkCounters idle, finished, live;  // outside sessions, all ended sessions, the live one (copy)
  std::thread link;
  std::atomic<bool> stop_link{false};
  ObserverFrame last_frame;
  std::uint32_t next_id = 0;
  double last_world_s = -1e9;  // when the last world request was answered (control thread)

  Impl(SlaveServer& o, const SlaveServerConfig& c)
      : owner(o), config(c), listener(c.listen), udp_holder(udp_socket(c.listen.host, listener.port())), udp(*udp_holder) {
    random_bytes(reinterpret_cast<std::uint8_t*>(&next_id), sizeof next_id);
    next_id &= 0x7fffffffu;
  }

  // The UDP socket takes the TCP port's number when it is free, any port otherwise.
  static std::unique_ptr<UdpSocket> udp_socket(const std::string& host, int port) {
    try {
      return std::make_unique<UdpSocket>(HostPort{host, port});
    } catch (const InputError&) {
      return std::make_unique<UdpSocket>(HostPort{host, 0});
    }
  }

  double clock_s() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); }

  void link_main();
  void control_pass(const std::atomic<bool>& stop);
  void accept_one();
  void open_master(std::unique_ptr<TcpStream> stream, const ClientHello& hello);
  void open_observer(std::unique_ptr<TcpStream> stream, const ClientHello& hello);
  // The first message on a new control channel, of type `expected`, into
  // `body`; false (the connection counted as refused, a failed tag also as
  // unauthenticated) for anything else. Nothing is sent back.
  bool receive_first(ControlChannel& channel, MessageType expected, json::Value& body);
  void serve_master_message();
  void serve_observer_message(std::size_t index);
  void finish_session();
  json::Value session_summary(const Session& s) const;
  bool answer_request(ControlChannel& channel, MessageType type, const std::string& body, bool may_command);
};

SlaveServer::SlaveServer(const SlaveServerConfig& config) {
  if (!config.open_slave) throw InputError("slave-serve: no slave to serve");
  impl_ = std::make_unique<Impl>(*this, config);
}

SlaveServer::~SlaveServer() {
  if (impl_) {
    impl_->stop_link.store(true);
    if (impl_->link.joinable()) impl_->link.join();
    if (impl_->session && impl_->session->loop) impl_->session->loop->stop();
  }
}

int SlaveServer::tcp_port() const noexcept { return impl_->listener.port(); }
int SlaveServer::udp_port() const noexcept { return impl_->udp.port(); }

int SlaveServer::observers() const {
  std::lock_guard<std::mutex> lock(impl_->observers_mutex);
  return static_cast<int>(impl_->observers.size());
}

LinkCounters SlaveServer::counters() const {
  std::lock_guard<std::mutex> lock(impl_->counters_mutex);
  LinkCounters all = impl_->idle;
  add(all, impl_->finished);
  add(all, impl_->live);
  return all;
}

void SlaveServer::run(const std::atomic<bool>& stop) {
  impl_->link = std::thread([this] {
    haptics::request_fifo_scheduling(kLinkThreadPriority);  // under load too: heartbeats and datagrams on time
    impl_->link_main();
  });
  while (!stop.load()) {
    impl_->control_pass(stop);
    if (config_sessions_done()) break;
  }
  if (impl_->session) {
    impl_->session->commands.push(kEnd);
    impl_->session->end_reason = impl_->session->end_reason.empty() ? "server_stopped" : impl_->session->end_reason;
    for (int i = 0; i < 400 && !impl_->session->retreat_done.load(); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    impl_->finish_session();
  }
  impl_->stop_link.store(true);
  if (impl_->link.joinable()) impl_->link.join();
}

bool SlaveServer::config_sessions_done() const {
  return impl_->config.sessions > 0 && sessions_served_.load() >= impl_->config.sessions && !impl_->session;
}

// ---- Link thread --------------------------------------------------------------------------

void SlaveServer::Impl::link_main() {
  std::uint8_t payload[kMaxDatagramBytes], datagram[kMaxDatagramBytes], buffer[kMaxDatagramBytes + 1];
  double next_frame = 0;
  const double frame_period = 1.0 / std::max(1.0, config.observer_rate_hz);
  while (!stop_link.load(std::memory_order_acquire)) {
    const double now = clock_s();
    {
      std::lock_guard<std::mutex> lock(session_mutex);
      Session* s = session.get();
      if (s) {
        for (Outbound o; s->outbound.pop(o);) {
          const std::size_t n = s->sender->seal(o.header, payload, encode(o.stream, payload), datagram);
          if (n && udp.send_to(s->master_udp, datagram, n)) ++s->receiver->counters().sent, s->receiver->counters().bytes_sent += n;
        }
      }
      // At most 512 datagrams a pass: a flood costs this thread, never the session's loop.
      for (int i = 0; i < 512; ++i) {
        const long k = udp.receive(buffer, sizeof buffer, nullptr);
        if (k < 0) break;
        const std::size_t size = static_cast<std::size_t>(std::min<long>(k, long(sizeof buffer)));
        if (s) {
          Inbound in;
          if (s->receiver->receive(buffer, size, in.datagram)) {
            in.t_s = now;
            if (!s->inbound.push(in)) ++s->receiver->counters().overflow;
          }
        } else {
          std::lock_guard<std::mutex> c(counters_mutex);
          ++idle.received;
          idle.bytes_received += size;
          DatagramHeader h;
          ++(decode_header(buffer, size, h) ? idle.wrong_session : idle.malformed);
        }
      }
      if (s) {
        s->receiver->counters().overflow += s->outbound_overflow.exchange(0);
        std::lock_guard<std::mutex> c(counters_mutex);
        live = s->receiver->counters();
      }
      // The newest frame to every observer, at their rate; a full socket skips it.
      if (now >= next_frame) {
        next_frame = now + frame_period;
        ObserverFrame f;
        if (s && s->frames.read(f)) last_frame = f;
        ObserverFrame out = last_frame;
        if (!s) out.master_connected = 0, out.t_s = now;
        const std::size_t n = encode(out, payload);
        std::lock_guard<std::mutex> o(observers_mutex);
        for (auto& ob : observers) {
          DatagramHeader h;
          h.type = DatagramType::observer_frame;
          h.t_send_s = now;
          const std::size_t d = ob->sender->seal(h, payload, n, datagram);
          if (d && udp.send_to(ob->udp, datagram, d))
            ++ob->frames_sent;
          else
            ++ob->frames_skipped;
        }
      }
    }
    udp.wait(2e-4);
  }
}

// ---- Control thread -----------------------------------------------------------------------

void SlaveServer::Impl::control_pass(const std::atomic<bool>&) {
  std::vector<pollfd> fds;
  fds.push_back({listener.fd(), POLLIN, 0});
  Session* s = session.get();
  if (s && s->channel) fds.push_back({s->channel->stream().fd(), POLLIN, 0});
  const std::size_t first_observer = fds.size();
  {
    std::lock_guard<std::mutex> lock(observers_mutex);
    for (auto& o : observers) fds.push_back({o->channel->stream().fd(), POLLIN, 0});
  }
  ::poll(fds.data(), fds.size(), 20);
  if (fds[0].revents & POLLIN) accept_one();
  if (s && s->channel && fds.size() > 1 && (fds[1].revents & (POLLIN | POLLHUP | POLLERR))) serve_master_message();
  for (std::size_t i = fds.size(); i-- > first_observer;)
    if (fds[i].revents & (POLLIN | POLLHUP | POLLERR)) serve_observer_message(i - first_observer);
  if (session && session->retreat_done.load(std::memory_order_acquire)) {
    if (session->end_reason.empty())
      session->end_reason = (session->faults.load() & kLinkFaultDead) ? "link_dead" : "ended";
    finish_session();
  }
}

void SlaveServer::Impl::accept_one() {
  const int fd = listener.accept();
  if (fd < 0) return;
  auto stream = std::make_unique<TcpStream>(fd);
  std::uint8_t in[kClientHelloBytes];
  ClientHello hello;
  // One second for the hello: a silent or garbled peer is dropped (counted).
  if (!stream->receive_all(in, sizeof in, 1.0) || !decode_hello(in, hello)) {
    owner.refused_connections_.fetch_add(1);
    return;
  }
  if (hello.role == Role::master)
    open_master(std::move(stream), hello);
  else
    open_observer(std::move(stream), hello);
}

bool SlaveServer::Impl::receive_first(ControlChannel& channel, MessageType expected, json::Value& body) {
  MessageType type{};
  try {
    if (channel.receive_json(type, body, 2.0) && type == expected) return true;
    owner.refused_connections_.fetch_add(1);
    return false;
  } catch (const InputError&) {
    // Another key (the tag fails) or not a message: nothing it could read is sent back.
    owner.refused_connections_.fetch_add(1);
    std::lock_guard<std::mutex> c(counters_mutex);
    ++idle.unauthenticated;
    return false;
  }
}

void SlaveServer::Impl::open_master(std::unique_ptr<TcpStream> stream, const ClientHello& hello) {
  ServerHello answer;
  std::uint8_t out[kServerHelloBytes];
  if (session) {
    answer.status = HelloStatus::busy;
    encode_hello(answer, out);
    stream->send_all(out, sizeof out, 1.0);
    owner.refused_connections_.fetch_add(1);
    return;
  }
  answer.session = ++next_id;
  answer.udp_port = static_cast<std::uint16_t>(udp.port());
  random_bytes(answer.nonce, kHelloNonceBytes);
  encode_hello(answer, out);
  if (!stream->send_all(out, sizeof out, 1.0)) return;
  auto s = std::make_unique<Session>();
  s->id = answer.session;
  s->keys = derive_session_keys(config.key, hello.nonce, answer.nonce);
  const SocketAddress peer = stream->peer();
  s->channel = std::make_unique<ControlChannel>(std::move(stream), s->keys.server_to_client, s->keys.client_to_server,
                                                kMaxClientMessageBytes);
  json::Value body;
  if (!receive_first(*s->channel, MessageType::setup, body)) return;
  try {
    const SessionRequest request = parse_session_request(body);
    s->device = config.open_slave(request.simulator);
    const haptics::SlaveSpecs& specs = s->device->specs();
    SlaveSafetySettings safety = config.safety;
    const double own_limit = specs.deflection_limit_V * specs.k_c_N_per_m * specs.S_m_per_V;
    safety.force_limit_N = own_limit > 0 ? own_limit : safety.force_limit_N;
    if (request.force_limit_N > 0) safety.force_limit_N = std::min(safety.force_limit_N, request.force_limit_N);
    safety.heartbeat_s = request.heartbeat_s;
    safety.dead_heartbeats = request.dead_heartbeats;
    s->retreat_time_s = safety.retreat_hold_s + safety.retreat_distance_m / safety.retreat_speed_m_per_s + 0.01;
    s->endpoint = std::make_unique<SlaveEndpoint>(*s->device, request.scheme, safety);
    s->master_udp = peer;
    if (s->master_udp.storage.ss_family == AF_INET)
      reinterpret_cast<sockaddr_in*>(&s->master_udp.storage)->sin_port = htons(static_cast<std::uint16_t>(request.udp_port));
    else
      reinterpret_cast<sockaddr_in6*>(&s->master_udp.storage)->sin6_port = htons(static_cast<std::uint16_t>(request.udp_port));
    s->receiver = std::make_unique<DatagramReceiver>(s->keys.master_to_slave, s->id);
    s->sender = std::make_unique<DatagramSender>(s->keys.slave_to_master, s->id);
    s->started_s = clock_s();
    s->endpoint->begin(s->started_s);
    SessionReply reply;
    reply.specs = specs;
    reply.slave_kind = config.slave_kind;
    reply.force_limit_N = safety.force_limit_N;
    const haptics::SlaveSample first = s->device->read();
    reply.first.z_m = reply.first.z_target_m = first.z_m;
    reply.first.force_N = first.force_N;
    reply.first.deflection_V = first.deflection_V;
    if (!config.record_dir.empty()) {
      json::Value meta;
      meta["mode"] = "link-slave";
      meta["end"] = "slave";
      meta["session"] = static_cast<unsigned long long>(s->id);
      meta["scheme"] = scheme_name(request.scheme.scheme);
      meta["slave"] = config.slave_kind;
      meta["simulator"] = request.simulator;
      s->recorder = std::make_unique<SessionRecorder>(
          config.record_dir + "/session-" + std::to_string(s->id) + ".tnrec", meta);
    }
    haptics::LoopConfig lc;
    lc.rate_hz = config.rate_hz;
    s->target = std::make_unique<SessionLoop>(*s, start);
    s->loop = std::make_unique<haptics::FixedRateLoop>(*s->target, lc);
    if (!s->channel->send_json(MessageType::setup_ok, session_reply_json(reply))) return;
  } catch (const std::runtime_error& e) {  // a refused request (InputError), a recording that cannot be written (FileError)
    json::Value err;
    err["error"] = e.what();
    s->channel->send_json(MessageType::error, err);
    owner.refused_connections_.fetch_add(1);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(session_mutex);
    session = std::move(s);
  }
  session->loop->start();
}

void SlaveServer::Impl::open_observer(std::unique_ptr<TcpStream> stream, const ClientHello& hello) {
  ServerHello answer;
  std::uint8_t out[kServerHelloBytes];
  {
    std::lock_guard<std::mutex> lock(observers_mutex);
    if (static_cast<int>(observers.size()) >= config.max_observers) answer.status = HelloStatus::full;
  }
  if (answer.status == HelloStatus::full) {
    encode_hello(answer, out);
    stream->send_all(out, sizeof out, 1.0);
    owner.refused_connections_.fetch_add(1);
    return;
  }
  answer.session = ++next_id;
  answer.udp_port = static_cast<std::uint16_t>(udp.port());
  random_bytes(answer.nonce, kHelloNonceBytes);
  encode_hello(answer, out);
  if (!stream->send_all(out, sizeof out, 1.0)) return;
  const SessionKeys keys = derive_session_keys(config.key, hello.nonce, answer.nonce);
  auto o = std::make_unique<Observer>();
  o->udp = stream->peer();
  o->channel = std::make_unique<ControlChannel>(std::move(stream), keys.server_to_client, keys.client_to_server,
                                                kMaxClientMessageBytes);
  json::Value body;
  if (!receive_first(*o->channel, MessageType::observe, body)) return;
  const json::Value* port = body.find("udp_port");
  if (!port || !port->is_number() || !(port->as_number() >= 1 && port->as_number() <= 65535)) {
    json::Value err;
    err["error"] = "observe: 'udp_port' missing or out of range";
    o->channel->send_json(MessageType::error, err);
    return;
  }
  if (o->udp.storage.ss_family == AF_INET)
    reinterpret_cast<sockaddr_in*>(&o->udp.storage)->sin_port = htons(static_cast<std::uint16_t>(port->as_number()));
  else
    reinterpret_cast<sockaddr_in6*>(&o->udp.storage)->sin6_port = htons(static_cast<std::uint16_t>(port->as_number()));
  o->sender = std::make_unique<DatagramSender>(keys.slave_to_master, answer.session);
  json::Value ok;
  ok["slave"] = config.slave_kind;
  ok["observer_rate_hz"] = config.observer_rate_hz;
  ok["sample"] = config.sample != nullptr;
  {
    std::lock_guard<std::mutex> s(session_mutex);
    ok["master_connected"] = session != nullptr;
    if (session) {
      ok["scheme"] = scheme_name(session->endpoint->params().scheme);
      ok["alpha_p"] = session->endpoint->params().alpha_p;
      ok["alpha_f"] = session->endpoint->params().alpha_f;
    }
  }
  if (!o->channel->send_json(MessageType::observe_ok, ok)) return;
  std::lock_guard<std::mutex> lock(observers_mutex);
  observers.push_back(std::move(o));
}

bool SlaveServer::Impl::answer_request(ControlChannel& channel, MessageType type, const std::string& body,
                                       bool may_command) {
  if (type == MessageType::image_request) {
    if (config.sample) return channel.send(MessageType::image, encode_height_map(*config.sample), 30.0);
    json::Value r;
    r["ok"] = false;
    r["error"] = "this slave has no sample image";
    return channel.send_json(MessageType::reply, r);
  }
  if (type == MessageType::world_request) {
    json::Value r;
    r["ok"] = false;
    if (!may_command) {
      owner.refused_commands_.fetch_add(1);
      r["error"] = "observers cannot ask the served world";
      return channel.send_json(MessageType::reply, r);
    }
    ServedWorld* world = session ? dynamic_cast<ServedWorld*>(session->device.get()) : nullptr;
    if (!world) {
      r["error"] = "this slave serves no world (telenano task-serve does)";
      return channel.send_json(MessageType::reply, r);
    }
    // At most world_rate_hz answers a second: a request sooner waits its turn.
    const double wait_s = last_world_s + 1.0 / config.world_rate_hz - clock_s();
    if (wait_s > 0) std::this_thread::sleep_for(std::chrono::duration<double>(wait_s));
    last_world_s = clock_s();
    std::string answer;
    try {
      answer = world->answer(json::parse(body, "world request"));
    } catch (const InputError& e) {
      r["error"] = e.what();
      return channel.send_json(MessageType::reply, r);
    }
    return channel.send(MessageType::world, answer, 30.0);
  }
  if (type == MessageType::command) {
    json::Value r;
    if (!may_command) {
      owner.refused_commands_.fetch_add(1);
      r["ok"] = false;
      r["error"] = "observers cannot command";
      return channel.send_json(MessageType::reply, r);
    }
    const json::Value c = json::parse(body, "command");
    const json::Value* kind = c.find("kind");
    if (kind && kind->is_string() && kind->as_string() == "reset_faults" && session) {
      r["ok"] = session->commands.push(kReset);
    } else {
      r["ok"] = false;
      r["error"] = "unknown command (expected {\"kind\": \"reset_faults\"})";
    }
    return channel.send_json(MessageType::reply, r);
  }
  return false;
}

void SlaveServer::Impl::serve_master_message() {
  Session& s = *session;
  MessageType type{};
  std::string body;
  bool ok = false;
  try {
    ok = s.channel->receive(type, body, 1.0);
  } catch (const InputError&) {
    std::lock_guard<std::mutex> c(counters_mutex);
    ++idle.unauthenticated;
    ok = false;
  }
  if (ok && type == MessageType::bye) {
    s.end_reason = "bye";
    s.commands.push(kEnd);
    return;
  }
  bool served = false;
  if (ok) {
    try {
      served = answer_request(*s.channel, type, body, true);
    } catch (const InputError&) {
      served = false;
    }
  }
  if (!served) {
    // The connection is gone or broke the protocol: the session ends (the slave withdraws).
    if (s.end_reason.empty()) s.end_reason = ok ? "protocol_error" : "connection_closed";
    s.commands.push(kEnd);
    s.channel.reset();
  }
}

void SlaveServer::Impl::serve_observer_message(std::size_t index) {
  Observer* o = nullptr;
  {
    std::lock_guard<std::mutex> lock(observers_mutex);
    if (index >= observers.size()) return;
    o = observers[index].get();
  }
  MessageType type{};
  std::string body;
  bool keep = false;
  try {
    keep = o->channel->receive(type, body, 1.0) && type != MessageType::bye &&
           answer_request(*o->channel, type, body, false);
  } catch (const InputError&) {
    keep = false;
  }
  if (!keep) {
    std::lock_guard<std::mutex> lock(observers_mutex);
    observers.erase(observers.begin() + long(index));
  }
}

json::Value SlaveServer::Impl::session_summary(const Session& s) const {
  const SlaveEndpoint& e = *s.endpoint;
  const SlaveEndpointStats& st = e.stats();
  json::Value o;
  o["session"] = s.id;
  o["scheme"] = scheme_name(e.params().scheme);
  o["master"] = s.master_udp.text();
  o["end"] = s.end_reason;
  o["duration_s"] = clock_s() - s.started_s;
  o["ticks"] = st.ticks;
  o["master_datagrams"] = st.master_datagrams;
  o["rtt_ms"] = st.rtt_s >= 0 ? json::Value(st.rtt_s * 1e3) : json::Value(nullptr);
  o["max_rtt_ms"] = st.max_rtt_s * 1e3;
  json::Array faults;
  for (std::size_t k = 0; k < kLinkFaultKinds; ++k)
    if (s.faults.load() & (1u << k)) faults.emplace_back(link_fault_name(k));
  o["faults"] = json::Value(faults);
  o["max_force_N"] = st.max_force_N;
  o["force_limit_N"] = e.safety().force_limit_N;
  o["force_limit_ticks"] = st.force_limit_ticks;
  o["retreat_started_s"] = st.retreat_started_s >= 0 ? json::Value(st.retreat_started_s - s.started_s) : json::Value(nullptr);
  o["datagrams"] = counters_json(s.receiver->counters(), false);
  const haptics::LoopStats& ls = s.loop->stats();
  json::Value loop;
  loop["ticks"] = ls.ticks;
  loop["deadline_misses"] = ls.deadline_misses;
  loop["scheduling"] = s.loop->scheduling();
  o["loop"] = loop;
  // The device's own view (a rig slave: its latched faults, its retreat, the
  // soft limit its approach set; docs/rig.md).
  const haptics::SlaveStatus ds = s.device->status();
  json::Value device;
  device["kind"] = ds.kind;
  json::Array device_faults;
  for (std::size_t k = 0; k < haptics::kSlaveFaultKinds; ++k)
    if (ds.faults & (1u << k)) device_faults.emplace_back(haptics::slave_fault_name(k));
  device["faults"] = json::Value(device_faults);
  device["retreated"] = ds.retreated;
  device["soft_limit_z_m"] = std::isfinite(ds.soft_limit_z_m) ? json::Value(ds.soft_limit_z_m) : json::Value(nullptr);
  o["device"] = device;
  return o;
}

void SlaveServer::Impl::finish_session() {
  session->loop->stop();
  json::Value summary = session_summary(*session);
  if (session->recorder) {
    const std::string error = session->recorder->close();
    json::Value rec;
    rec["path"] = session->recorder->path();
    rec["samples"] = static_cast<unsigned long long>(session->recorder->samples());
    rec["dropped"] = static_cast<unsigned long long>(session->recorder->dropped());
    rec["error"] = error.empty() ? json::Value(nullptr) : json::Value(error);
    summary["recording"] = rec;
  }
  {
    std::lock_guard<std::mutex> lock(observers_mutex);
    summary["observers"] = static_cast<unsigned long long>(observers.size());
  }
  if (session->channel) session->channel->send_json(MessageType::status, summary);
  {
    std::lock_guard<std::mutex> lock(session_mutex);
    {
      std::lock_guard<std::mutex> c(counters_mutex);
      add(finished, session->receiver->counters());
      live = LinkCounters{};
    }
    session.reset();
  }
  owner.sessions_served_.fetch_add(1);
  if (config.report) config.report(summary);
}

}  // namespace telenano::link
