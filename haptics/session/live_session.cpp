#include "haptics/session/live_session.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "physics/core/error.hpp"

namespace telenano::haptics {

namespace {
double wall_now_s() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

const char* command_name(haptics::LoopCommand::Kind kind) {
  using K = haptics::LoopCommand::Kind;
  switch (kind) {
    case K::ResetFaults: return "reset_faults";
    case K::SetCursor: return "set_cursor";
    case K::SetTipXY: return "set_tip_xy";
    case K::SetScaling: return "set_scaling";
    case K::SetPassivityDamping: return "set_passivity_damping";
    case K::Stop: return "stop";
  }
  return "?";
}
}  // namespace

LiveSession::LiveSession(const physics::Params& params, const haptics::SessionConfig& config)
    : rows_queue_(std::make_unique<haptics::RecordQueue>()),
      session_(std::make_unique<haptics::TeleopSession>(params, config)) {
  history_.resize(kHistoryRows);
  spring_N_per_m_ = config.spring_N_per_m;
  spring_max_N_ = config.spring_max_force_N;
  batch_.reserve(haptics::RecordQueue::capacity());
  session_->set_record_queue(rows_queue_.get());
  session_->start();
  last_flush_wall_s_ = wall_now_s();
  link_ = std::thread([this] { link_main(); });
}

LiveSession::~LiveSession() {
  stop_.store(true, std::memory_order_release);
  if (link_.joinable()) link_.join();
  session_->stop();
  // The last rows after the link stopped, then the file.
  drain_rows();
  std::lock_guard<std::mutex> lock(mutex_);
  writer_.reset();
}

void LiveSession::post(const haptics::LoopCommand& command) {
  std::lock_guard<std::mutex> lock(mutex_);
  pending_.push_back(command);
}

void LiveSession::event(const json::Value& data) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (writer_) pending_events_.push_back(data);
}

void LiveSession::set_finger_force(double F_N) {
  if (std::isfinite(F_N)) F_N = std::clamp(F_N, -spring_max_N_, spring_max_N_);
  const double previous = finger_N_.exchange(F_N, std::memory_order_acq_rel);
  const bool changed = std::isnan(previous) != std::isnan(F_N) || (std::isfinite(F_N) && std::abs(F_N - previous) > 1e-4);
  if (!changed) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (writer_) {
    json::Value e;
    e["kind"] = "finger_force";
    e["F_N"] = std::isfinite(F_N) ? json::Value(F_N) : json::Value(nullptr);
    pending_events_.push_back(std::move(e));
  }
}

void LiveSession::follow_path(std::vector<Eigen::Vector2d> path_m, double speed_m_per_s) {
  std::lock_guard<std::mutex> lock(mutex_);
  path_ = std::move(path_m);
  path_speed_ = speed_m_per_s;
  path_new_ = true;
  following_.store(path_.size() >= 2 && speed_m_per_s > 0, std::memory_order_release);
  path_progress_.store(0, std::memory_order_release);
  if (writer_) {
    json::Value e;
    e["kind"] = "follow_path";
    e["points"] = static_cast<unsigned long>(path_.size());
    e["speed_m_per_s"] = speed_m_per_s;
    pending_events_.push_back(std::move(e));
  }
}

void LiveSession::copy_since(std::uint64_t& next, std::vector<haptics::TeleopRecord>& out) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::uint64_t oldest = history_count_ > kHistoryRows ? history_count_ - kHistoryRows : 0;
  if (next < oldest) next = oldest;
  for (; next < history_count_; ++next) out.push_back(history_[next % kHistoryRows]);
}

void LiveSession::start_recording(const std::string& path, const json::Value& meta, bool from_first_row) {
  auto writer = std::make_unique<RecordingWriter>(path, meta);  // throws before anything changes
  std::lock_guard<std::mutex> lock(mutex_);
  // Under the lock the link adds rows to the history and the writer at once:
  // the rows copied here and those it adds next neither overlap nor miss one.
  if (from_first_row)
    for (std::uint64_t i = history_count_ > kHistoryRows ? history_count_ - kHistoryRows : 0; i < history_count_; ++i)
      writer->add_sample(history_[i % kHistoryRows]);
  writer_ = std::move(writer);
  recording_error_.clear();
  pending_events_.clear();
}

void LiveSession::stop_recording() {
  std::lock_guard<std::mutex> lock(mutex_);
  writer_.reset();  // flushes and closes
}

bool LiveSession::recording() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return writer_ != nullptr;
}

std::string LiveSession::recording_path() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return writer_ ? writer_->path() : std::string();
}

std::string LiveSession::recording_error() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return recording_error_;
}

std::uint64_t LiveSession::recorded_samples() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return writer_ ? writer_->samples() : 0;
}

// ---- The link thread ---------------------------------------------------------------

void LiveSession::link_main() {
  double previous = wall_now_s();
  auto next_wake = std::chrono::steady_clock::now();
  while (!stop_.load(std::memory_order_acquire)) {
    const double now = wall_now_s();
    max_link_gap_s_.store(std::max(max_link_gap_s_.load(std::memory_order_relaxed), now - previous),
                          std::memory_order_release);
    previous = now;
    drain_rows();
    forward_commands(last_t_s_);
    drive_path(now);
    // The finger: cursor = x_m + F/k (the spring hand of haptics/devices/operators.hpp).
    if (const double F = finger_N_.load(std::memory_order_acquire); std::isfinite(F))
      session_->send({haptics::LoopCommand::Kind::SetCursor, last_x_m_ + F / spring_N_per_m_});
    next_wake += std::chrono::microseconds(static_cast<long>(kLinkPeriod_s * 1e6));
    const auto late = std::chrono::steady_clock::now();
    if (next_wake < late) next_wake = late;  // no catch-up bursts
    std::this_thread::sleep_until(next_wake);
  }
}

void LiveSession::forward_commands(double t_s) {
  std::deque<haptics::LoopCommand> commands;
  std::vector<json::Value> events;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    commands.swap(pending_);
    events.swap(pending_events_);
  }
  std::size_t sent = 0;
  for (const auto& c : commands) {
    if (!session_->send(c)) break;  // the loop's queue is full: the rest waits for the next pass
    ++sent;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  for (std::size_t i = commands.size(); i-- > sent;) pending_.push_front(commands[i]);
  if (!writer_) return;
  for (std::size_t i = 0; i < sent; ++i) {
    // The cursor moves every frame: those are recorded too (the operator's input).
    json::Value e;
    e["kind"] = command_name(commands[i].kind);
    e["a"] = commands[i].a;
    e["b"] = commands[i].b;
    writer_->add_event(t_s, e);
  }
  for (const auto& e : events) writer_->add_event(t_s, e);
}

void LiveSession::drive_path(double wall_s) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (path_new_) {
      path_new_ = false;
      path_start_wall_s_ = wall_s;
      link_path_ = path_;
      link_speed_ = path_speed_;
      path_lengths_.assign(1, 0.0);
      for (std::size_t i = 1; i < link_path_.size(); ++i)
        path_lengths_.push_back(path_lengths_.back() + (link_path_[i] - link_path_[i - 1]).norm());
    }
  }
  if (!following_.load(std::memory_order_acquire) || link_path_.size() < 2) return;
  const auto& path = link_path_;
  const double speed = link_speed_;
  // Arc length covered so far, and the point there.
  const double total = path_lengths_.back();
  const double s = std::min(total, speed * (wall_s - path_start_wall_s_));
  std::size_t i = 1;
  while (i + 1 < path.size() && path_lengths_[i] < s) ++i;
  const double segment = path_lengths_[i] - path_lengths_[i - 1];
  const double u = segment > 0 ? (s - path_lengths_[i - 1]) / segment : 1.0;
  const Eigen::Vector2d p = path[i - 1] + u * (path[i] - path[i - 1]);
  session_->send({haptics::LoopCommand::Kind::SetTipXY, p.x(), p.y()});
  path_progress_.store(total > 0 ? s / total : 1.0, std::memory_order_release);
  if (s >= total) following_.store(false, std::memory_order_release);
}

void LiveSession::drain_rows() {
  batch_.clear();
  for (haptics::TeleopRecord r; rows_queue_->pop(r);) batch_.push_back(r);
  const double now = wall_now_s();
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& r : batch_) {
    history_[history_count_ % kHistoryRows] = r;
    ++history_count_;
    if (writer_) writer_->add_sample(r);
  }
  if (!batch_.empty()) last_t_s_ = batch_.back().t_s, last_x_m_ = batch_.back().master_x_m;
  rows_received_.store(history_count_, std::memory_order_release);
  if (writer_ && now - last_flush_wall_s_ >= kFlushPeriod_s) {
    try {
      writer_->flush();
    } catch (const FileError& e) {
      recording_error_ = e.what();
      writer_.reset();  // disk full or gone: stop recording rather than the session
    }
    last_flush_wall_s_ = now;
  }
}

}  // namespace telenano::haptics
