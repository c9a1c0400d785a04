#include "haptics/link/session_recorder.hpp"

#include <chrono>

#include "physics/core/error.hpp"

namespace telenano::link {

SessionRecorder::SessionRecorder(const std::string& path, const json::Value& meta)
    : path_(path), writer_(path, meta), queue_(std::make_unique<haptics::SpscQueue<haptics::TeleopRecord, 4096>>()) {
  thread_ = std::thread([this] { run(); });
}

SessionRecorder::~SessionRecorder() {
  try {
    close();
  } catch (...) {
  }
}

void SessionRecorder::push(const haptics::TeleopRecord& row) noexcept {
  if (!queue_->push(row)) dropped_.fetch_add(1, std::memory_order_relaxed);
}

// Every 20 ms: the queued rows into the writer's buffer; every 100 ms to
// the kernel (4096 rows hold 4 s at 1 kHz, far beyond a pass).
void SessionRecorder::run() {
  auto last_flush = std::chrono::steady_clock::now();
  for (bool last = false; !last;) {
    last = stop_.load(std::memory_order_acquire);
    for (haptics::TeleopRecord r; queue_->pop(r);) {
      writer_.add_sample(r);
      samples_.fetch_add(1, std::memory_order_relaxed);
    }
    const auto now = std::chrono::steady_clock::now();
    if (error_.empty() && (last || now - last_flush >= std::chrono::milliseconds(100))) {
      try {
        writer_.flush();
      } catch (const FileError& e) {
        error_ = e.what();
      }
      last_flush = now;
    }
    if (!last) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

std::string SessionRecorder::close() {
  if (closed_) return error_;
  closed_ = true;
  stop_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
  if (error_.empty()) {
    try {
      writer_.close();
    } catch (const FileError& e) {
      error_ = e.what();
    }
  }
  return error_;
}

}  // namespace telenano::link
