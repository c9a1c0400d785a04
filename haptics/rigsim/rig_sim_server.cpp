#include "haptics/rigsim/rig_sim_server.hpp"

#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>

#include "haptics/nanonis/functions.hpp"
#include "physics/core/error.hpp"
#include "physics/core/seeded_random.hpp"

namespace telenano::rigsim {

namespace {

using namespace telenano::nanonis;

// The arguments of `Fn` from a request body, checked to end it.
template <class Fn>
typename Fn::Args args_of(const std::vector<std::uint8_t>& body) {
  Reader r(body);
  typename Fn::Args a = Fn::Args::read(r);
  if (r.remaining() != 0)
    throw ProtocolError(std::to_string(r.remaining()) + " bytes after the arguments (at byte " + std::to_string(r.offset()) + ")");
  return a;
}

template <class Returns>
std::vector<std::uint8_t> returns_of(const Returns& x) {
  Writer w;
  x.write(w);
  return w.take();
}

void sleep_s(double s) { std::this_thread::sleep_for(std::chrono::duration<double>(s)); }

std::string timestamp_now() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%d.%m.%Y %H:%M:%S", std::localtime(&t));
  return buf;
}

struct Reply {
  std::vector<std::uint8_t> returns;
  ErrorSection error;
};

Reply ok(std::vector<std::uint8_t> r = {}) { return {std::move(r), {}}; }
Reply failure(const std::string& why) { return {{}, {true, why}}; }

}  // namespace

const char* fault_kind_names() { return "none|garbage|late|drop|out-of-order|malformed|nan|error"; }

FaultKind parse_fault_kind(const std::string& n) {
  if (n == "none") return FaultKind::none;
  if (n == "garbage") return FaultKind::garbage;
  if (n == "late") return FaultKind::late;
  if (n == "drop") return FaultKind::drop;
  if (n == "out-of-order") return FaultKind::out_of_order;
  if (n == "malformed") return FaultKind::malformed;
  if (n == "nan") return FaultKind::nan;
  if (n == "error") return FaultKind::error;
  throw InputError("--fault '" + n + "' (expected " + fault_kind_names() + ")");
}

RigSimServer::RigSimServer(VirtualAfm& afm, const RigSimOptions& options)
    : afm_(afm), options_(options), listener_(options.bind, options.port) {}

RigSimServer::~RigSimServer() { stop(); }

std::vector<std::uint8_t> RigSimServer::respond(const std::string& command, const std::vector<std::uint8_t>& body) {
  namespace fn = nanonis::fn;
  Reply reply;
  try {
    // ---- Z-Controller
    if (command == fn::ZPosSet::name) {
      const float z = args_of<fn::ZPosSet>(body).value;
      if (!std::isfinite(z)) reply = failure("ZCtrl.ZPosSet: Z is not a number");
      else if (z > afm_.z_high_m() || z < afm_.z_low_m()) reply = failure("ZCtrl.ZPosSet: Z outside the Z limits");
      else if (!afm_.set_z(z)) reply = failure("ZCtrl.ZPosSet: to change the Z-position of the tip, the Z-controller must be switched OFF");
      else reply = ok();
    } else if (command == fn::ZPosGet::name) {
      args_of<fn::ZPosGet>(body);
      reply = ok(returns_of(fn::F32{static_cast<float>(afm_.z_m())}));
    } else if (command == fn::ZCtrlOnOffSet::name) {
      const std::uint32_t on = args_of<fn::ZCtrlOnOffSet>(body).value;
      if (on > 1) reply = failure("ZCtrl.OnOffSet: status must be 0 (off) or 1 (on)");
      else afm_.set_z_controller(on == 1), reply = ok();
    } else if (command == fn::ZCtrlOnOffGet::name) {
      args_of<fn::ZCtrlOnOffGet>(body);
      reply = ok(returns_of(fn::U32{afm_.z_controller_on() ? 1u : 0u}));
    } else if (command == fn::ZCtrlSetpntSet::name) {
      afm_.set_setpoint(args_of<fn::ZCtrlSetpntSet>(body).value);
      reply = ok();
    } else if (command == fn::ZCtrlSetpntGet::name) {
      args_of<fn::ZCtrlSetpntGet>(body);
      reply = ok(returns_of(fn::F32{static_cast<float>(afm_.setpoint())}));
    } else if (command == fn::ZCtrlWithdraw::name) {
      const auto a = args_of<fn::ZCtrlWithdraw>(body);
      afm_.withdraw();
      if (a.wait_until_finished) {
        const auto start = std::chrono::steady_clock::now();
        while (afm_.withdrawing() && !stopping_.load() &&
               (a.timeout_ms < 0 ||
                std::chrono::steady_clock::now() - start < std::chrono::milliseconds(a.timeout_ms)))
          sleep_s(1e-3);
      }
      reply = ok();
    } else if (command == fn::ZCtrlLimitsGet::name) {
      args_of<fn::ZCtrlLimitsGet>(body);
      reply = ok(returns_of(fn::ZCtrlLimitsGet::Returns{static_cast<float>(afm_.z_high_m()), static_cast<float>(afm_.z_low_m())}));
    } else if (command == fn::ZCtrlStatusGet::name) {
      args_of<fn::ZCtrlStatusGet>(body);
      reply = ok(returns_of(fn::U16{static_cast<std::uint16_t>(afm_.z_status())}));
      // ---- Follow Me
    } else if (command == fn::FolMeXYPosSet::name) {
      const auto a = args_of<fn::FolMeXYPosSet>(body);
      if (!std::isfinite(a.x_m) || !std::isfinite(a.y_m)) {
        reply = failure("FolMe.XYPosSet: X or Y is not a number");
      } else {
        afm_.move_xy(a.x_m, a.y_m);
        while (a.wait_end_of_move && afm_.moving() && !stopping_.load()) sleep_s(1e-3);
        reply = ok();
      }
    } else if (command == fn::FolMeXYPosGet::name) {
      const std::uint32_t wait = args_of<fn::FolMeXYPosGet>(body).value;
      if (wait) sleep_s(2e-3);  // a full acquisition period of new data
      const auto [x, y] = afm_.xy_m();
      reply = ok(returns_of(fn::FolMeXYPosGet::Returns{x, y}));
    } else if (command == fn::FolMeSpeedSet::name) {
      const auto a = args_of<fn::FolMeSpeedSet>(body);
      if (!(a.speed_m_per_s > 0)) reply = failure("FolMe.SpeedSet: the speed must be positive");
      else afm_.set_speed(a.speed_m_per_s, a.custom == 1), reply = ok();
    } else if (command == fn::FolMeSpeedGet::name) {
      args_of<fn::FolMeSpeedGet>(body);
      const auto [v, custom] = afm_.speed();
      reply = ok(returns_of(fn::FolMeSpeed{static_cast<float>(v), custom ? 1u : 0u}));
    } else if (command == fn::FolMeStop::name) {
      args_of<fn::FolMeStop>(body);
      afm_.stop_xy();
      reply = ok();
      // ---- Signals
    } else if (command == fn::SignalsNamesGet::name) {
      args_of<fn::SignalsNamesGet>(body);
      reply = ok(returns_of(fn::SignalsNamesGet::Returns{afm_.signal_names()}));
    } else if (command == fn::SignalsValsGet::name) {
      const auto a = args_of<fn::SignalsValsGet>(body);
      if (a.wait_newest) sleep_s(2e-3);
      fn::SignalsValsGet::Returns out;
      for (std::int32_t i : a.indexes) {
        if (i < 0 || i > 127) {
          reply = failure("Signals.ValsGet: signal index " + std::to_string(i) + " is not in 0..127");
          break;
        }
        out.values.push_back(options_.fault.kind == FaultKind::nan &&
                                     requests_.load() > options_.fault.after_requests
                                 ? std::numeric_limits<float>::quiet_NaN()
                                 : static_cast<float>(afm_.signal(i)));
      }
      if (!reply.error.error) reply = ok(returns_of(out));
      // ---- Scan
    } else if (command == fn::ScanFrameGet::name) {
      args_of<fn::ScanFrameGet>(body);
      const core::HeightMap& s = afm_.scan();
      const float w = static_cast<float>(s.xreal_m), h = static_cast<float>(s.yreal_m);
      reply = ok(returns_of(fn::ScanFrameGet::Returns{static_cast<float>(s.xoff_m) + 0.5f * w,
                                                      static_cast<float>(s.yoff_m) + 0.5f * h, w, h, 0.0f}));
    } else if (command == fn::ScanBufferGet::name) {
      args_of<fn::ScanBufferGet>(body);
      const core::HeightMap& s = afm_.scan();
      reply = ok(returns_of(fn::ScanBufferGet::Returns{{VirtualAfm::kZ, VirtualAfm::kDeflection}, s.xres, s.yres}));
    } else if (command == fn::ScanFrameDataGrab::name) {
      const auto a = args_of<fn::ScanFrameDataGrab>(body);
      const core::HeightMap& s = afm_.scan();
      if (a.channel != std::uint32_t(VirtualAfm::kZ) && a.channel != std::uint32_t(VirtualAfm::kDeflection)) {
        reply = failure("Scan.FrameDataGrab: channel " + std::to_string(a.channel) +
                        " is not an acquired channel (Scan.BufferSet)");
      } else {
        fn::ScanFrameDataGrab::Returns out;
        out.channel_name = a.channel == std::uint32_t(VirtualAfm::kZ) ? "Z" : "Deflection";
        out.rows = s.yres, out.columns = s.xres;
        out.data.resize(std::size_t(s.xres) * std::size_t(s.yres), 0.0f);
        if (a.channel == std::uint32_t(VirtualAfm::kZ))
          for (std::size_t i = 0; i < out.data.size(); ++i) out.data[i] = static_cast<float>(s.data[i]);
        out.direction_up = 0;
        reply = ok(returns_of(out));
      }
      // ---- Oscilloscope High Resolution
    } else if (command == fn::OsciHRChSet::name) {
      const std::int32_t ch = args_of<fn::OsciHRChSet>(body).value;
      if (ch < 0 || ch > 15) reply = failure("OsciHR.ChSet: channel index must be 0..15");
      else {
        std::lock_guard<std::mutex> lock(osci_mutex_);
        osci_channel_ = ch;
        reply = ok();
      }
    } else if (command == fn::OsciHROversamplSet::name) {
      const std::int32_t idx = args_of<fn::OsciHROversamplSet>(body).value;
      if (idx < 0 || idx > 10) reply = failure("OsciHR.OversamplSet: oversampling index must be 0..10");
      else {
        std::lock_guard<std::mutex> lock(osci_mutex_);
        osci_oversampling_ = idx;
        reply = ok();
      }
    } else if (command == fn::OsciHRSamplesSet::name) {
      const std::int32_t n = args_of<fn::OsciHRSamplesSet>(body).value;
      if (n < 1 || n > (1 << 22)) reply = failure("OsciHR.SamplesSet: number of samples must be 1..4194304");
      else {
        std::lock_guard<std::mutex> lock(osci_mutex_);
        osci_samples_ = n;
        reply = ok();
      }
    } else if (command == fn::OsciHRRun::name) {
      args_of<fn::OsciHRRun>(body);
      reply = ok();
    } else if (command == fn::OsciHROsciDataGet::name) {
      const auto a = args_of<fn::OsciHROsciDataGet>(body);
      int channel, index, n;
      {
        std::lock_guard<std::mutex> lock(osci_mutex_);
        channel = osci_channel_, index = osci_oversampling_, n = osci_samples_;
      }
      fn::OsciHROsciDataGet::Returns out;
      out.t0 = timestamp_now();
      out.dt_s = 1e-6 * std::pow(2.0, index);
      const double duration = out.dt_s * n;
      // The next trigger (immediate mode): the acquisition takes its time.
      if (a.data_to_get == 1) sleep_s(std::min(duration, std::max(0.0, a.timeout_s)));
      if (a.data_to_get == 1 && duration > a.timeout_s) {
        out.timed_out = 1;
      } else if (channel == 0) {
        out.y = afm_.deflection_burst(out.dt_s, std::size_t(n));  // input 0: the deflection
      } else {
        out.y.assign(std::size_t(n), 0.0f);
      }
      reply = ok(returns_of(out));
    } else {
      reply = failure(command + ": this function is not implemented by telenano rig-sim");
    }
  } catch (const ProtocolError& e) {
    reply = failure(command + ": malformed arguments: " + e.what());
  }
  if (options_.fault.kind == FaultKind::error && requests_.load() > options_.fault.after_requests)
    reply = failure(command + ": simulated controller error (rig-sim --fault error)");
  Writer w;
  w.bytes(std::string_view(reinterpret_cast<const char*>(reply.returns.data()), reply.returns.size()));
  write_error(w, reply.error);
  return w.take();
}

void RigSimServer::serve(Connection& c) {
  core::SeededRandom garbage(requests_.load() + 17);
  try {
    for (;;) {
      std::array<std::uint8_t, kHeaderSize> header{};
      // Wait in short slices so that a stop is seen.
      while (!c.stream.readable(0.05))
        if (stopping_.load()) throw LinkError(LinkError::Kind::closed, "server stopping");
      c.stream.recv_exact(header.data(), header.size(), 5.0);
      const RequestHeader h = decode_request_header(header);
      std::vector<std::uint8_t> body(static_cast<std::size_t>(h.body_size));
      c.stream.recv_exact(body.data(), body.size(), 5.0);
      const std::uint64_t n = requests_.fetch_add(1) + 1;
      std::vector<std::uint8_t> returns = respond(h.command, body);
      if (!h.send_response) continue;
      const FaultKind fault = n > options_.fault.after_requests ? options_.fault.kind : FaultKind::none;
      std::string name = h.command;
      std::vector<std::uint8_t> message;
      switch (fault) {
        case FaultKind::drop:  // the peer sees the connection end
          c.stream.shutdown();
          return;
        case FaultKind::late: sleep_s(options_.fault.delay_s); break;
        case FaultKind::out_of_order: name = h.command == "Bias.Get" ? "Bias.Set" : "Bias.Get"; break;
        case FaultKind::malformed: returns.resize(returns.size() >= 5 ? returns.size() - 5 : 0); break;
        case FaultKind::garbage:
          message.resize(kHeaderSize + 24);
          for (auto& b : message) b = static_cast<std::uint8_t>(garbage.next_u64());
          break;
        default: break;
      }
      if (message.empty()) {
        const auto head = encode_response_header({name, static_cast<std::int32_t>(returns.size())});
        message.assign(head.begin(), head.end());
        message.insert(message.end(), returns.begin(), returns.end());
      }
      c.stream.send_all(message.data(), message.size(), 5.0);
    }
  } catch (const std::exception&) {
    // A closed or broken connection, or a header that breaks the format: done.
  }
}

void RigSimServer::reap(bool all) {
  std::lock_guard<std::mutex> lock(connections_mutex_);
  for (auto it = connections_list_.begin(); it != connections_list_.end();) {
    if (all) it->stream.shutdown();
    if (all || it->done.load()) {
      if (it->thread.joinable()) it->thread.join();
      it = connections_list_.erase(it);
    } else {
      ++it;
    }
  }
}

void RigSimServer::run(const std::atomic<bool>& stop) {
  while (!stop.load() && !stopping_.load()) {
    std::optional<TcpStream> s = listener_.accept(0.05);
    reap(false);
    if (!s) continue;
    std::lock_guard<std::mutex> lock(connections_mutex_);
    if (int(connections_list_.size()) >= options_.max_clients) continue;  // refused: closed at once
    connections_.fetch_add(1);
    Connection& c = connections_list_.emplace_back();
    c.stream = std::move(*s);
    c.thread = std::thread([this, &c] {
      serve(c);
      c.done = true;
    });
  }
  stopping_ = true;
  reap(true);
}

void RigSimServer::start() {
  own_stop_ = false;
  own_thread_ = std::thread([this] { run(own_stop_); });
}

void RigSimServer::stop() {
  own_stop_ = true;
  stopping_ = true;
  if (own_thread_.joinable()) own_thread_.join();
}

}  // namespace telenano::rigsim
