// The calibration wizard's worker (app/gui/mode_calibrate.hpp): one
// calibration at a time on its own thread, so the window stays responsive
// while a rig approaches and records in real time. It opens the slave, runs
// the calibration `telenano calibrate` runs (app/cli/calibration_run.hpp:
// the same code), closes the slave (its outputs left safe: a rig's z
// retracted) and publishes the outcome. cancel() stops the procedure at its
// next tick; the slave is closed the same way, and how far z backed off is
// measured. The UI thread reads progress() and outcome() each frame.
#pragma once

#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "app/cli/calibration_run.hpp"

namespace telenano::app::gui {

class CalibrationWorker {
 public:
  enum class State { idle, opening, running, done, failed, cancelled };

  CalibrationWorker() = default;
  ~CalibrationWorker();  // cancels and joins
  CalibrationWorker(const CalibrationWorker&) = delete;
  CalibrationWorker& operator=(const CalibrationWorker&) = delete;

  // Starts `kind` on `slave` (a finished run is joined first); false while one runs.
  bool start(CalibrationKind kind, const SlaveOptions& slave, const physics::Params& params,
             const CalibrationSettings& settings);
  void cancel();
  // Cancels and waits for the thread (the slave closed).
  void stop_and_join();
  bool busy() const;

  struct Progress {
    State state = State::idle;
    CalibrationKind kind = CalibrationKind::deflection;
    std::string slave;        // the --slave text
    double slave_time_s = 0;  // the procedure's clock
    double wall_s = 0;        // since start()
    std::string message;      // failed or cancelled: why; done: the slave closed
    double backed_off_m = 0;  // z moved away from the sample when the slave closed (a rig's retreat)
    haptics::SlaveStatus status;  // the slave's at the end
    std::optional<std::string> beside;  // the calibration file the slave applies by itself (--save's)
  };
  Progress progress() const;
  // The last calibration done (null before one is).
  std::shared_ptr<const CalibrationOutcome> outcome() const;

 private:
  void run(CalibrationKind kind, SlaveOptions slave, CalibrationSettings settings);
  void finish(State state, const std::string& message);

  mutable std::mutex mutex_;
  Progress progress_;
  std::shared_ptr<const CalibrationOutcome> outcome_;
  physics::Params params_;  // the run's (the slave reads them while it lives)
  std::chrono::steady_clock::time_point started_;
  std::atomic<bool> stop_{false};
  std::atomic<double> slave_time_s_{0};
  std::thread thread_;
};

const char* calibration_state_name(CalibrationWorker::State state);

}  // namespace telenano::app::gui
