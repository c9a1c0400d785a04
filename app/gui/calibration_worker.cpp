#include "app/gui/calibration_worker.hpp"

#include <exception>

namespace telenano::app::gui {

const char* calibration_state_name(CalibrationWorker::State state) {
  switch (state) {
    case CalibrationWorker::State::idle: return "idle";
    case CalibrationWorker::State::opening: return "opening";
    case CalibrationWorker::State::running: return "running";
    case CalibrationWorker::State::done: return "done";
    case CalibrationWorker::State::failed: return "failed";
    case CalibrationWorker::State::cancelled: return "cancelled";
  }
  return "?";
}

CalibrationWorker::~CalibrationWorker() { stop_and_join(); }

void CalibrationWorker::stop_and_join() {
  cancel();
  if (thread_.joinable()) thread_.join();
}

bool CalibrationWorker::start(CalibrationKind kind, const SlaveOptions& slave, const physics::Params& params,
                              const CalibrationSettings& settings) {
  if (busy()) return false;
  if (thread_.joinable()) thread_.join();
  stop_ = false;
  slave_time_s_ = 0;
  params_ = params;
  started_ = std::chrono::steady_clock::now();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    progress_ = Progress{};
    progress_.state = State::opening;
    progress_.kind = kind;
    progress_.slave = slave.slave;
  }
  thread_ = std::thread([this, kind, slave, settings] { run(kind, slave, settings); });
  return true;
}

void CalibrationWorker::cancel() { stop_ = true; }

bool CalibrationWorker::busy() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return progress_.state == State::opening || progress_.state == State::running;
}

CalibrationWorker::Progress CalibrationWorker::progress() const {
  std::lock_guard<std::mutex> lock(mutex_);
  Progress p = progress_;
  p.slave_time_s = slave_time_s_.load(std::memory_order_relaxed);
  if (p.state == State::opening || p.state == State::running)
    p.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  return p;
}

std::shared_ptr<const CalibrationOutcome> CalibrationWorker::outcome() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return outcome_;
}

void CalibrationWorker::finish(State state, const std::string& message) {
  std::lock_guard<std::mutex> lock(mutex_);
  progress_.state = state;
  progress_.message = message;
  progress_.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
}

void CalibrationWorker::run(CalibrationKind kind, SlaveOptions slave_options, CalibrationSettings settings) {
  std::unique_ptr<CliSlave> slave;
  // Closes the slave (a rig's outputs left safe) and measures how far z went from the sample.
  const auto close_slave = [&] {
    if (!slave) return;
    haptics::SlaveDevice& device = slave->device();
    const double z_before = device.read().z_m;
    device.close();
    const double z_after = device.read().z_m;
    std::lock_guard<std::mutex> lock(mutex_);
    progress_.status = device.status();
    progress_.backed_off_m = z_before - z_after;  // slave z grows toward the sample
  };
  try {
    slave = open_calibration_slave(slave_options, params_, kind);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      progress_.state = State::running;
      progress_.beside = calibration_save_path(*slave);
    }
    auto outcome = std::make_shared<CalibrationOutcome>(run_calibration(kind, *slave, params_, settings, &stop_, &slave_time_s_));
    close_slave();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      outcome_ = std::move(outcome);
    }
    finish(State::done, "the slave was closed (its outputs left safe)");
  } catch (const std::exception& e) {
    const bool cancelled = stop_.load();
    try {
      close_slave();
    } catch (const std::exception&) {
    }
    finish(cancelled ? State::cancelled : State::failed,
           cancelled ? "cancelled: the procedure stopped and the slave was closed (its outputs left safe)" : e.what());
  }
}

}  // namespace telenano::app::gui
