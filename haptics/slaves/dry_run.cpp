#include "haptics/slaves/dry_run.hpp"

#include <cstring>

#include "physics/core/json.hpp"

namespace telenano::haptics {

DryRunLog::DryRunLog(std::ostream& out) : out_(out), start_(std::chrono::steady_clock::now()) {
  out_ << "t_s,target,value,unit\n";
  writer_ = std::thread([this] {
    while (!stop_.load(std::memory_order_acquire)) {
      drain();
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    drain();
  });
}

DryRunLog::~DryRunLog() {
  stop_.store(true, std::memory_order_release);
  if (writer_.joinable()) writer_.join();
  out_.flush();
}

bool DryRunLog::record(const char* target, double value, const char* unit) noexcept {
  DryRunEntry e;
  e.t_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::strncpy(e.target, target, sizeof(e.target) - 1);
  std::strncpy(e.unit, unit, sizeof(e.unit) - 1);
  e.value = value;
  if (!queue_.push(e)) {
    dropped_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  recorded_.fetch_add(1, std::memory_order_relaxed);
  return true;
}

void DryRunLog::drain() {
  for (DryRunEntry e; queue_.pop(e);)
    out_ << json::format_number(e.t_s) << ',' << e.target << ',' << json::format_number(e.value) << ',' << e.unit << '\n';
}

}  // namespace telenano::haptics
