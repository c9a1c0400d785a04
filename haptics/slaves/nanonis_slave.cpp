#include "haptics/slaves/nanonis_slave.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "haptics/nanonis/functions.hpp"
#include "physics/core/error.hpp"
#include "physics/core/json.hpp"

namespace telenano::haptics {

namespace {

namespace fn = nanonis::fn;
// The model's offset moves by this fraction of a force mismatch per measurement.
constexpr double kForceGain = 0.05;
// The model has lost step when its z and the measured one differ by more
// than this for longer than kMismatchTime_s.
constexpr double kZMismatch_m = 0.3e-6, kMismatchTime_s = 0.1;

std::string fmt(double x) { return json::format_number(x); }

std::int32_t find_signal(const std::vector<std::string>& names, const std::string& wanted, const std::string& where) {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == wanted) return static_cast<std::int32_t>(i);
  std::string some;
  for (std::size_t i = 0; i < names.size() && i < 8; ++i) some += (i ? ", " : "") + names[i];
  throw InputError(where + ": the controller has no signal '" + wanted + "' (Signals.NamesGet: " + some +
                   (names.size() > 8 ? ", ..." : "") + "; rig keys z_signal, deflection_signal)");
}

}  // namespace

NanonisSlave::NanonisSlave(const RigConfig& rig, const NanonisSlaveOptions& options)
    : rig_(rig), options_(options), guard_(rig.limits, -1, 1), start_(std::chrono::steady_clock::now()) {
  if (!options_.model_params) throw InputError("nanonis slave: no parameter set for the local model");
  const std::string where = "nanonis://" + options_.host + ":" + std::to_string(options_.port);
  try {
    proc_ = std::make_unique<nanonis::Client>(options_.host, options_.port, options_.connect_timeout_s);
    const auto names = proc_->call<fn::SignalsNamesGet>({}).names;
    z_index_ = find_signal(names, rig_.nanonis.z_signal, where);
    deflection_index_ = find_signal(names, rig_.nanonis.deflection_signal, where);
    const auto limits = proc_->call<fn::ZCtrlLimitsGet>({});
    const double a = rig_.nanonis.z_sign * limits.low_m, b = rig_.nanonis.z_sign * limits.high_m;
    const double margin = rig_.limits.travel_margin_m;
    if (!(std::abs(b - a) > 2 * margin))
      throw InputError(where + ": the Z range [" + fmt(limits.low_m) + ", " + fmt(limits.high_m) +
                       "] m is narrower than twice travel_margin_m");
    guard_.set_range(std::min(a, b) + margin, std::max(a, b) - margin);
    // The Z controller off for as long as the slave drives z.
    send_set(*proc_, fn::ZCtrlOnOffSet::name, 0, "1");
    if (!options_.dry_run && proc_->call<fn::ZCtrlOnOffGet>({}).value != 0)
      throw InputError(where + ": the Z controller did not switch off (ZCtrl.OnOffGet says on)");
    send_set(*proc_, fn::FolMeSpeedSet::name, rig_.limits.xy_slew_m_per_s, "m/s");
    const double Z = proc_->call<fn::ZPosGet>({}).value;
    const auto xy = proc_->call<fn::FolMeXYPosGet>({0});
    const auto vals = proc_->call<fn::SignalsValsGet>({{deflection_index_}, 0}).values;
    if (vals.size() != 1) throw nanonis::ProtocolError("Signals.ValsGet: " + std::to_string(vals.size()) + " values for 1 index");
    x_offset_m_ = xy.x_m - options_.model.x0_m, y_offset_m_ = xy.y_m - options_.model.y0_m;
    guard_.start(rig_.nanonis.z_sign * Z, options_.model.x0_m, options_.model.y0_m);
    z_command_m_ = guard_.z_reference_m();
    x_command_m_ = x_reference_m_ = options_.model.x0_m;
    y_command_m_ = y_reference_m_ = options_.model.y0_m;
    newest_.z_m = guard_.z_reference_m(), newest_.deflection_V = vals[0];
    newest_.x_m = x_reference_m_, newest_.y_m = y_reference_m_;
  } catch (...) {
    nanonis::rethrow_as_input_error(where);
  }

  specs_.name = "nanonis (" + where + ")";
  specs_.z_min_m = guard_.z_min_m();
  specs_.z_max_m = guard_.z_max_m();
  specs_.position_resolution_m = 0;
  specs_.k_c_N_per_m = rig_.k_c_N_per_m;
  specs_.S_m_per_V = rig_.bridge.sensitivity_m_per_V;
  specs_.deflection_limit_V = rig_.bridge.amplifier_limit_V;
  specs_.force_resolution_N = 0;
  specs_.simulated = false;

  history_.resize(kHistory);
  build_model(options_.model.initial_gap_m, 0, x_reference_m_, y_reference_m_);
  io_ = std::thread([this] { io_main(); });
}

NanonisSlave::~NanonisSlave() { close(); }

double NanonisSlave::now_s() const noexcept {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

// A Set that changes the controller: logged instead under --dry-run.
bool NanonisSlave::send_set(nanonis::Client& link, const char* what, double value, const char* unit) {
  if (options_.dry_run) return options_.dry_run->record(what, value, unit);
  const std::string name = what;
  if (name == fn::ZPosSet::name)
    link.call<fn::ZPosSet>({static_cast<float>(value)});
  else if (name == fn::ZCtrlOnOffSet::name)
    link.call<fn::ZCtrlOnOffSet>({static_cast<std::uint32_t>(value)});
  else if (name == fn::FolMeSpeedSet::name)
    link.call<fn::FolMeSpeedSet>({static_cast<float>(value), 1});
  else
    throw InputError(std::string("nanonis slave: no Set named ") + what);
  return true;
}

// ---- The local model --------------------------------------------------------------

void NanonisSlave::build_model(double gap_m, double preload_N, double x_m, double y_m) {
  NanoSimulatorOptions o = options_.model;
  o.initial_gap_m = gap_m;
  o.preload_N = preload_N;
  o.x0_m = x_m, o.y0_m = y_m;
  o.thermal_noise = false;
  model_ = std::make_unique<NanoSimulatorSlave>(*options_.model_params, o);
  model_offset_m_ = model_->stage_position_m() - guard_.z_reference_m();
  history_next_ = history_count_ = 0;
  const SlaveSample m = model_->read();
  sample_ = m;
  sample_.z_m = guard_.z_reference_m();
  sample_.x_m = x_m, sample_.y_m = y_m;
}

void NanonisSlave::begin_loop() {
  const SlaveSample now = measure();
  guard_.start(now.z_m, x_reference_m_, y_reference_m_);
  z_command_m_ = guard_.z_reference_m();
  z_command_t_s_ = now_s();
  ++z_seq_;
  const double threshold_N = rig_.approach.contact_threshold_V * rig_.k_c_N_per_m * rig_.bridge.sensitivity_m_per_V;
  const double a0_margin = 1e-9;
  if (now.force_N > threshold_N)
    build_model(10e-9, now.force_N, x_reference_m_, y_reference_m_);  // pressing: the model presses as hard
  else if (contact_known_)
    build_model(std::max(a0_margin, contact_z_m_ - now.z_m), 0, x_reference_m_, y_reference_m_);
  else
    build_model(options_.model.initial_gap_m, 0, x_reference_m_, y_reference_m_);
  model_error_sum2_ = 0, model_error_count_ = 0;
}

void NanonisSlave::correct_model(const NanonisMeasurement& m) noexcept {
  // The model's state when it had the measured one's history.
  const HistoryEntry* h = nullptr;
  double best = 1e300;
  for (std::size_t i = 0; i < history_count_; ++i) {
    const HistoryEntry& e = history_[(history_next_ + kHistory - 1 - i) % kHistory];
    const double d = std::abs(e.t_s - m.model_t_s);
    if (d < best) best = d, h = &e;
    if (e.t_s < m.model_t_s) break;
  }
  if (!h || best > 0.05) return;
  const double kS = rig_.k_c_N_per_m * rig_.bridge.sensitivity_m_per_V;
  const double F_meas = kS * (m.deflection_V + rig_.bridge.gain_2 * rig_.bridge.offset_V);
  const double threshold_N = rig_.approach.contact_threshold_V * kS;
  if (std::max(F_meas, h->force_N) > threshold_N) {
    // Either side presses: the force says how far the model's surface is off.
    const double e = F_meas - h->force_N;
    model_offset_m_ += kForceGain * e / rig_.k_c_N_per_m;
    model_error_sum2_ += e * e;
    ++model_error_count_;
    model_rms_N_.store(std::sqrt(model_error_sum2_ / double(model_error_count_)), std::memory_order_relaxed);
  }
  // z in step: a model whose stage is far from the measured one is a fault.
  z_mismatch_s_ = std::abs(m.z_m - h->z_m) > kZMismatch_m ? z_mismatch_s_ + dt_s_ : 0.0;
  if (z_mismatch_s_ > kMismatchTime_s) {
    guard_.latch(kSlaveFaultDevice, "the local model lost step with the measured z");
    withdraw_requested_.store(true);
  }
}

// ---- The loop's side --------------------------------------------------------------

void NanonisSlave::command_z(double z_m) noexcept {
  if (guard_.faulted()) return;
  const double z = guard_.next_z(z_m, dt_s_);
  if (z != z_command_m_.load(std::memory_order_relaxed)) {
    z_command_m_.store(z, std::memory_order_relaxed);
    z_command_t_s_.store(now_s(), std::memory_order_relaxed);
    z_seq_.fetch_add(1, std::memory_order_release);
  }
}

void NanonisSlave::set_xy(double x_m, double y_m) noexcept {
  if (guard_.faulted()) return;
  guard_.next_xy(x_m, y_m, dt_s_);
  if (x_m != x_reference_m_ || y_m != y_reference_m_) {
    x_reference_m_ = x_m, y_reference_m_ = y_m;
    x_command_m_.store(x_m, std::memory_order_relaxed);
    y_command_m_.store(y_m, std::memory_order_relaxed);
    xy_seq_.fetch_add(1, std::memory_order_release);
  }
}

void NanonisSlave::retreat() noexcept {
  guard_.latch(kSlaveFaultLoop, "the loop latched a fault and asked for the retreat");
  withdraw_requested_.store(true, std::memory_order_release);
}

void NanonisSlave::advance(double t_s, double dt_s) noexcept {
  dt_s_ = std::clamp(std::isfinite(dt_s) ? dt_s : 1e-3, 1e-6, 0.1);
  NanonisMeasurement m;
  if (measurements_.read(m)) {
    correct_model(m);
    last_used_ = m;
  }
  model_->command_z(guard_.z_reference_m() + model_offset_m_);
  model_->set_xy(x_reference_m_, y_reference_m_);
  model_->advance(t_s, dt_s_);
  const SlaveSample s = model_->read();
  history_[history_next_] = {now_s(), s.force_N, s.z_m - model_offset_m_, model_offset_m_};
  history_next_ = (history_next_ + 1) % kHistory;
  history_count_ = std::min(kHistory, history_count_ + 1);
  sample_ = s;
  sample_.z_m = s.z_m - model_offset_m_;
  sample_.x_m = x_reference_m_, sample_.y_m = y_reference_m_;
  sample_.fault = guard_.faulted();
}

SlaveTruth NanonisSlave::truth() const noexcept {
  SlaveTruth t = model_->truth();
  t.stage_z_m -= model_offset_m_;
  return t;
}

// ---- The link thread --------------------------------------------------------------

void NanonisSlave::fail(std::uint32_t bit, const std::string& message) noexcept {
  guard_.latch(bit, message.c_str());
  withdraw_requested_.store(true, std::memory_order_release);
}

void NanonisSlave::withdraw_now() noexcept {
  if (withdrawn_.exchange(true)) return;
  if (options_.dry_run) {
    options_.dry_run->record(fn::ZCtrlWithdraw::name, 1, "1");
    return;
  }
  // A fresh connection: the link's may be out of step or gone.
  try {
    nanonis::Client c(options_.host, options_.port, 1.0);
    c.set_timeout(5.0);
    c.call<fn::ZCtrlWithdraw>({1, 3000});
  } catch (const std::exception& e) {
    std::lock_guard<std::mutex> lock(status_mutex_);
    withdraw_note_ = std::string("; the withdraw failed: ") + e.what();
  }
}

void NanonisSlave::io_iteration(nanonis::Client& link, std::uint64_t iteration) {
  std::uint64_t calls = 0;
  const std::uint64_t zs = z_seq_.load(std::memory_order_acquire);
  if (zs != sent_z_seq_ || iteration == 0) {
    const double z = z_command_m_.load(std::memory_order_relaxed);
    const double t_issue = z_command_t_s_.load(std::memory_order_relaxed);
    const double t0 = now_s();
    send_set(link, fn::ZPosSet::name, rig_.nanonis.z_sign * z, "m");
    const double t1 = now_s();
    ++calls;
    sent_z_seq_ = zs, issue_t_ = t_issue, arrive_t_ = 0.5 * (t0 + t1);
  }
  const std::uint64_t xys = xy_seq_.load(std::memory_order_acquire);
  if (xys != sent_xy_seq_) {
    const double x = x_command_m_.load(std::memory_order_relaxed) + x_offset_m_;
    const double y = y_command_m_.load(std::memory_order_relaxed) + y_offset_m_;
    if (options_.dry_run) {
      options_.dry_run->record("FolMe.XYPosSet.x", x, "m");
      options_.dry_run->record("FolMe.XYPosSet.y", y, "m");
    } else {
      link.call<fn::FolMeXYPosSet>({x, y, 0});
      ++calls;
    }
    sent_xy_seq_ = xys;
  }
  const double t0 = now_s();
  const auto vals = link.call<fn::SignalsValsGet>({{z_index_, deflection_index_}, 0}).values;
  const double t1 = now_s();
  ++calls;
  if (vals.size() != 2)
    throw nanonis::ProtocolError("Signals.ValsGet: " + std::to_string(vals.size()) + " values for 2 indexes");
  NanonisMeasurement m;
  {
    std::lock_guard<std::mutex> lock(status_mutex_);
    m = newest_;
  }
  if (iteration % 20 == 0) {
    const auto xy = link.call<fn::FolMeXYPosGet>({0});
    ++calls;
    m.x_m = xy.x_m - x_offset_m_, m.y_m = xy.y_m - y_offset_m_;
  }
  if (!std::isfinite(vals[0]) || !std::isfinite(vals[1]) || !std::isfinite(m.x_m) || !std::isfinite(m.y_m))
    return fail(kSlaveFaultNonFinite, "the controller sent a NaN or Inf (Signals.ValsGet / FolMe.XYPosGet)");
  if (std::abs(vals[1]) >= rig_.bridge.amplifier_limit_V * (1 - 1e-3))
    return fail(kSlaveFaultSaturation, "the deflection reached the amplifier limit (" + fmt(vals[1]) + " V)");
  m.seq += 1;
  m.request_t_s = t0;
  m.t_s = 0.5 * (t0 + t1);
  m.model_t_s = issue_t_ + (m.t_s - arrive_t_);
  m.z_m = rig_.nanonis.z_sign * vals[0];
  m.deflection_V = vals[1];
  measurements_.publish(m);
  {
    std::lock_guard<std::mutex> lock(status_mutex_);
    newest_ = m;
    latencies_.push(t1 - t0);
    requests_ += calls;
  }
  measured_.notify_all();
}

void NanonisSlave::io_main() {
  std::unique_ptr<nanonis::Client> link;
  try {
    link = std::make_unique<nanonis::Client>(options_.host, options_.port, rig_.nanonis.reply_timeout_s);
  } catch (const std::exception& e) {
    fail(kSlaveFaultLinkLost, std::string("the link could not connect: ") + e.what());
  }
  const auto period = std::chrono::duration<double>(options_.io_period_s);
  auto next = std::chrono::steady_clock::now();
  std::uint64_t iteration = 0, window_count = 0;
  double window_start = now_s();
  while (!stop_.load(std::memory_order_acquire)) {
    if (withdraw_requested_.load(std::memory_order_acquire)) withdraw_now();
    if (!guard_.faulted() && link) {
      try {
        io_iteration(*link, iteration++);
        ++window_count;
      } catch (const nanonis::LinkError& e) {
        fail(e.kind() == nanonis::LinkError::Kind::timeout ? kSlaveFaultReplyLate : kSlaveFaultLinkLost,
             std::string("link: ") + e.what());
      } catch (const nanonis::OutOfOrder& e) {
        fail(kSlaveFaultOutOfOrder, std::string("link: ") + e.what());
      } catch (const nanonis::ProtocolError& e) {
        fail(kSlaveFaultMalformed, std::string("link: ") + e.what());
      } catch (const nanonis::ControllerError& e) {
        fail(kSlaveFaultDevice, std::string("controller: ") + e.what());
      }
      // The link's rate over half a second.
      const double t = now_s();
      if (t - window_start >= 0.5) {
        const double rate = double(window_count) / (t - window_start);
        {
          std::lock_guard<std::mutex> lock(status_mutex_);
          rate_hz_ = rate;
        }
        if (rate < rig_.nanonis.min_io_rate_hz && !guard_.faulted())
          fail(kSlaveFaultTooSlow, "the link answered " + fmt(rate) + " times per second, below min_io_rate_hz = " +
                                       fmt(rig_.nanonis.min_io_rate_hz));
        window_start = t, window_count = 0;
      }
    }
    next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
    const auto now = std::chrono::steady_clock::now();
    if (next < now - 10 * period) next = now;
    std::this_thread::sleep_until(next);
  }
}

// ---- Procedures -----------------------------------------------------------------

SlaveSample NanonisSlave::sample_of(const NanonisMeasurement& m) const noexcept {
  SlaveSample s;
  s.z_m = m.z_m;
  s.x_m = m.x_m, s.y_m = m.y_m;
  s.deflection_V = m.deflection_V + rig_.bridge.gain_2 * rig_.bridge.offset_V;
  s.force_N = rig_.k_c_N_per_m * rig_.bridge.sensitivity_m_per_V * s.deflection_V;
  s.deflection_saturated = std::abs(m.deflection_V) >= rig_.bridge.amplifier_limit_V * (1 - 1e-3);
  s.fault = guard_.faulted();
  return s;
}

SlaveSample NanonisSlave::measure() {
  // The first measurement whose request went out after this call.
  const double asked = now_s();
  std::unique_lock<std::mutex> lock(status_mutex_);
  const double wait_s = std::max(4 * rig_.nanonis.reply_timeout_s, 0.05);
  measured_.wait_for(lock, std::chrono::duration<double>(wait_s),
                     [&] { return newest_.request_t_s >= asked || guard_.faulted(); });
  return sample_of(newest_);
}

double NanonisSlave::deflection_burst(double rate_hz, std::size_t n, std::vector<double>& volts) {
  // OsciHR: 1 MS/s divided by 2^index; the index whose rate is nearest.
  int index = 0;
  while (index < 10 && 1e6 / std::pow(2.0, index + 1) >= rate_hz * 0.999) ++index;
  std::lock_guard<std::mutex> lock(proc_mutex_);
  try {
    proc_->set_timeout(std::max(5.0, 3.0 * double(n) / (1e6 / std::pow(2.0, index))));
    proc_->call<fn::OsciHRChSet>({rig_.nanonis.oscilloscope_channel});
    proc_->call<fn::OsciHROversamplSet>({index});
    proc_->call<fn::OsciHRSamplesSet>({static_cast<std::int32_t>(n)});
    proc_->call<fn::OsciHRRun>({});
    const auto data = proc_->call<fn::OsciHROsciDataGet>({1, proc_->timeout_s()});
    proc_->set_timeout(options_.connect_timeout_s);
    if (data.timed_out) throw InputError("OsciHR.OsciDataGet: the oscilloscope timed out");
    volts.clear();
    for (float v : data.y) volts.push_back(double(v) + rig_.bridge.gain_2 * rig_.bridge.offset_V);
    return data.dt_s;
  } catch (...) {
    nanonis::rethrow_as_input_error("thermal burst");
  }
}

void NanonisSlave::set_soft_limit(double z_max_m) {
  guard_.set_soft_limit(z_max_m);
  contact_z_m_ = z_max_m - rig_.limits.beyond_contact_m;
  contact_known_ = true;
}

SlaveStatus NanonisSlave::status() const {
  SlaveStatus s;
  s.kind = "nanonis";
  s.faults = guard_.faults();
  s.retreated = withdrawn_.load();
  if (guard_.has_soft_limit()) s.soft_limit_z_m = guard_.soft_limit_m();
  {
    std::lock_guard<std::mutex> lock(status_mutex_);
    s.fault_message = std::string(guard_.message()) + withdraw_note_;
    s.io_rate_hz = rate_hz_;
    s.requests = requests_;
  }
  latencies_.quantiles(s.latency_p50_s, s.latency_p99_s);
  if (model_error_count_ > 0) s.model_force_rms_error_N = model_rms_N_.load();
  return s;
}

void NanonisSlave::close() noexcept {
  if (stop_.exchange(true)) return;
  if (io_.joinable()) io_.join();
  // After a fault the tip is withdrawn (if the link thread has not yet).
  if (guard_.faulted() || withdraw_requested_.load()) return withdraw_now();
  // Otherwise z backs off by the retreat distance at the retreat speed
  // (ZCtrl.ZPosSet, 1 ms apart) and stays there, the Z controller off: the
  // next session's approach finds the surface close by.
  std::lock_guard<std::mutex> lock(proc_mutex_);
  try {
    double z = guard_.z_reference_m();
    const double target = std::max(guard_.z_min_m(), z - rig_.limits.retreat_distance_m);
    const double step = rig_.limits.retreat_speed_m_per_s * 1e-3;
    while (z > target) {
      z = std::max(target, z - step);
      send_set(*proc_, fn::ZPosSet::name, rig_.nanonis.z_sign * z, "m");
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  } catch (const std::exception&) {
    withdraw_now();  // the procedures' connection failed: try a fresh one
  }
}

}  // namespace telenano::haptics
