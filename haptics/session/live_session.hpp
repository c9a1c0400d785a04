// The app's side of a running teleoperation session: the TeleopSession (the
// loop thread), and one helper thread, the link, that
//   - is the single producer of the loop's command queue: the UI posts
//     commands here (mutex, never touching the loop), the link forwards them;
//   - drives a drawn tip path (tactile mode) by sending SetTipXY every 5 ms;
//   - is the single consumer of the loop's log rows (every tick): it keeps
//     the last minute for the plots and, while recording, appends them and
//     the UI's events to the recording, handing them to the kernel at least
//     every 50 ms (so a kill loses at most that; issue 6 allows 100 ms).
// The UI thread reads the newest snapshot from the session directly and
// copies log rows out with copy_since(); nothing is shared with the loop.
#pragma once

#include <atomic>
#include <cstdint>
#include <deque>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <Eigen/Core>

#include "haptics/session/recording.hpp"
#include "haptics/session/teleop_session.hpp"
#include "haptics/session/teleoperator.hpp"

namespace telenano::haptics {

class LiveSession {
 public:
  static constexpr std::size_t kHistoryRows = 60000;  // 60 s at 1 kHz
  static constexpr double kLinkPeriod_s = 0.005;
  static constexpr double kFlushPeriod_s = 0.05;

  // Builds the session (telenano::InputError for bad parameters) and starts
  // the loop and the link.
  LiveSession(const physics::Params& params, const haptics::SessionConfig& config);
  ~LiveSession();
  LiveSession(const LiveSession&) = delete;
  LiveSession& operator=(const LiveSession&) = delete;

  haptics::TeleopSession& session() { return *session_; }
  const haptics::TeleopSession& session() const { return *session_; }
  // UI thread: the newest snapshot (false: none new since the last call).
  bool latest(haptics::TeleopSnapshot& out) { return session_->latest(out); }

  // Any thread: queue a command for the loop; also recorded as an event.
  void post(const haptics::LoopCommand& command);
  // Record a UI event ({"kind": ..., ...}) at the current loop time.
  void event(const json::Value& data);

  // The operator's finger as a force [N] (positive toward the sample): the
  // link keeps the spring hand's cursor at x_m + F/k every pass, so the hand
  // pushes with F whatever the arm does. NaN hands the cursor back to post().
  void set_finger_force(double F_N);
  double finger_force() const { return finger_N_.load(std::memory_order_acquire); }

  // Tactile mode: move the tip along `path_m` (sample x, y in metres) at
  // `speed_m_per_s`, starting now. An empty path stops.
  void follow_path(std::vector<Eigen::Vector2d> path_m, double speed_m_per_s);
  bool following_path() const { return following_.load(std::memory_order_acquire); }
  double path_progress() const { return path_progress_.load(std::memory_order_acquire); }  // 0..1

  // Log rows: every row has an index (0, 1, ...). Appends the rows from
  // `next` on that are still kept and sets `next` past the last one.
  void copy_since(std::uint64_t& next, std::vector<haptics::TeleopRecord>& out) const;
  std::uint64_t rows_received() const { return rows_received_.load(std::memory_order_acquire); }

  // Recording: telenano::FileError when the file cannot be created. With
  // `from_first_row` the rows the loop logged before this call (all of them
  // while the session is younger than the history, 60 s) go in first, so a
  // recording asked for at start-up holds the session from its first tick.
  void start_recording(const std::string& path, const json::Value& meta, bool from_first_row = false);
  void stop_recording();
  bool recording() const;
  std::string recording_path() const;
  std::uint64_t recorded_samples() const;
  // Why the last recording stopped by itself ("" when it did not).
  std::string recording_error() const;

  // The link's own timing: the longest gap between two of its passes [s].
  double max_link_gap_s() const { return max_link_gap_s_.load(std::memory_order_acquire); }

 private:
  void link_main();
  void forward_commands(double t_s);
  void drive_path(double wall_s);
  void drain_rows();

  std::unique_ptr<haptics::RecordQueue> rows_queue_;
  std::unique_ptr<haptics::TeleopSession> session_;

  // UI -> link.
  mutable std::mutex mutex_;
  std::deque<haptics::LoopCommand> pending_;
  std::vector<json::Value> pending_events_;
  std::vector<Eigen::Vector2d> path_;
  double path_speed_ = 0;
  bool path_new_ = false;

  // Link -> UI (under mutex_).
  std::vector<haptics::TeleopRecord> history_;  // ring of kHistoryRows
  std::uint64_t history_count_ = 0;             // rows ever stored
  std::unique_ptr<RecordingWriter> writer_;
  std::string recording_error_;

  // Link thread state.
  std::vector<haptics::TeleopRecord> batch_;
  std::vector<Eigen::Vector2d> link_path_;
  std::vector<double> path_lengths_;
  double link_speed_ = 0;
  double path_start_wall_s_ = 0, last_t_s_ = 0, last_flush_wall_s_ = 0;
  std::thread link_;
  std::atomic<bool> stop_{false}, following_{false};
  std::atomic<double> path_progress_{0}, max_link_gap_s_{0};
  std::atomic<double> finger_N_{std::numeric_limits<double>::quiet_NaN()};
  double spring_N_per_m_ = 500, spring_max_N_ = 18, last_x_m_ = 0;
  std::atomic<std::uint64_t> rows_received_{0};
};

}  // namespace telenano::haptics
