// The slave's record of a link session (docs/network.md, "Recording"): the
// session file at the slave, the truth of what the tip did, one row per
// slave tick in the recording format of haptics/session/recording.hpp
// (`telenano replay` reads it like the master's), with the link's delay per
// sample (how old the master's data used that tick was).
// The loop pushes rows into a bounded queue (no allocation, no I/O in the
// tick; a full queue drops the row and counts it); the recorder's own thread
// writes them and hands them to the kernel every 100 ms.
#pragma once

#include <atomic>
#include <memory>
#include <string>
#include <thread>

#include "haptics/loop/spsc_queue.hpp"
#include "haptics/session/recording.hpp"
#include "haptics/session/teleop_snapshot.hpp"
#include "physics/core/json.hpp"

namespace telenano::link {

class SessionRecorder {
 public:
  // Creates `path` (telenano::FileError when it cannot) with `meta` in its header.
  SessionRecorder(const std::string& path, const json::Value& meta);
  ~SessionRecorder();
  SessionRecorder(const SessionRecorder&) = delete;
  SessionRecorder& operator=(const SessionRecorder&) = delete;

  // Loop side.
  void push(const haptics::TeleopRecord& row) noexcept;
  // Writes what is queued, the end record, and closes; idempotent. The
  // error of a failed write (empty: none).
  std::string close();

  const std::string& path() const { return path_; }
  std::uint64_t samples() const { return samples_.load(); }
  std::uint64_t dropped() const { return dropped_.load(); }

 private:
  void run();
  std::string path_;
  haptics::RecordingWriter writer_;
  std::unique_ptr<haptics::SpscQueue<haptics::TeleopRecord, 4096>> queue_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> samples_{0}, dropped_{0};
  std::string error_;
  bool closed_ = false;
};

}  // namespace telenano::link
