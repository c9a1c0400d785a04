// The calibration wizard (issue 14, docs/rig.md "Calibrations", docs/
// user-guide.md "Calibration"): the calibrations `telenano calibrate` runs
// (app/cli/calibration_run.hpp, the same code), step by step on the slave
// chosen in the tele-touch panel (sim, comedi:sim, a rig file, nanonis://):
//   1. the kind (deflection S and V_off, Fig. 3.5; spring constant by the
//      thermal noise; the stage's steps, Fig. 3.17) and what it does;
//   2. Run: off the UI thread (app/gui/calibration_worker.hpp), its progress
//      here and in the status bar; Cancel stops it and leaves the slave safe;
//   3. the result with its uncertainty, the plot of the data it came from
//      (the approach-retract line, the thermal spectrum with its fit, the
//      averaged step responses);
//   4. Save the calibration file (merged as `calibrate -o` merges), and
//      Apply: the session drives the slave with it (?cal=FILE).
// The slave is the session's (the chooser here or in tele-touch picks it);
// the session is held (stopped) while the wizard is open: the slave is the
// wizard's.
#pragma once

#include <memory>
#include <string>

#include "app/gui/calibration_worker.hpp"
#include "app/gui/mode.hpp"
#include "app/gui/plot.hpp"
#include "app/gui/session_host.hpp"
#include "app/gui/slave_chooser.hpp"

namespace telenano::app::gui {

class CalibrateMode final : public GuiMode {
 public:
  CalibrateMode(ModeHost& host, SessionHost& session);
  ModeKind kind() const override { return ModeKind::calibrate; }
  void enter() override;
  void leave() override;
  void pull() override;
  void controls() override;
  void plots(ImVec2 size) override;
  ModeLayout layout() const override { return {"2-D", "OM  optical microscope", 0.34f}; }
  std::optional<ModeStatus> status() const override;
  std::optional<std::string> action(const std::string& name, const std::vector<std::string>& args) override;
  void readouts(UiProbe& probe) const override;

 private:
  std::string run(CalibrationKind kind);
  std::string save(const std::string& path);
  std::string apply();
  void result_panel();
  void update_plot();

  ModeHost& host_;
  SessionHost& session_;
  CalibrationWorker worker_;
  CalibrationWorker::Progress progress_;                 // this frame's copy
  std::shared_ptr<const CalibrationOutcome> outcome_;   // the shown result
  CalibrationKind kind_ = CalibrationKind::deflection;
  char cantilever_[128] = {};
  char save_path_[512] = {};
  std::string saved_;                 // the last file written
  std::string save_error_;
  unsigned long long frames_while_running_ = 0;  // frames drawn while the worker ran
  Plot plot_;
  SlaveChooser chooser_;
};

}  // namespace telenano::app::gui
