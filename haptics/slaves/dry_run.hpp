// --dry-run (docs/rig.md "Safety"): a hardware slave that would write a
// value (a D/A code, a Nanonis Set command) logs it here instead. The
// producer is the thread that would have written it (the loop tick, or a
// slave's I/O thread) and never blocks or allocates: entries go through a
// lock-free queue, and a writer thread of the log prints them as CSV
// (t_s,target,value,unit) to its stream.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <ostream>
#include <thread>

#include "haptics/loop/spsc_queue.hpp"

namespace telenano::haptics {

struct DryRunEntry {
  double t_s = 0;
  char target[40] = {};   // e.g. "ao1.2" (subdevice.channel) or "ZCtrl.ZPosSet"
  double value = 0;
  char unit[4] = {};      // "V", "m", "m/s", "1"
};

class DryRunLog {
 public:
  // Starts the writer thread; the header line goes out first.
  explicit DryRunLog(std::ostream& out);
  ~DryRunLog();  // flushes what is queued and joins the writer
  DryRunLog(const DryRunLog&) = delete;
  DryRunLog& operator=(const DryRunLog&) = delete;

  // One producer at a time; false (and counted) when the queue is full.
  bool record(const char* target, double value, const char* unit) noexcept;
  std::uint64_t dropped() const noexcept { return dropped_.load(); }
  std::uint64_t recorded() const noexcept { return recorded_.load(); }

 private:
  void drain();
  std::ostream& out_;
  SpscQueue<DryRunEntry, 1 << 15> queue_;
  std::chrono::steady_clock::time_point start_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> dropped_{0}, recorded_{0};
  std::thread writer_;
};

}  // namespace telenano::haptics
