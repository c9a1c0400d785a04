// One calibration as `telenano calibrate` and the app's calibration wizard
// run it (docs/rig.md "Calibrations"): one source for both. The slave opened
// for it (the in-process simulator with its thermal noise on), the rig it
// reads its constants from, the procedure of haptics/calibration/ paced by
// a ProcedureClock (stoppable, its time readable from another thread), the
// JSON object `calibrate` prints, the plot of the data it came from, and
// the calibration file it saves (merged with what the file holds).
#pragma once

#include <atomic>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/cli/slave_cli.hpp"
#include "app/edge/line_plot.hpp"
#include "haptics/calibration/calibrations.hpp"
#include "physics/core/json.hpp"
#include "physics/params/params.hpp"

namespace telenano::app {

enum class CalibrationKind { deflection, spring_constant, stage };

// The kinds in their order: the name (`calibrate KIND`, the wizard), what
// it does (the command's help, the wizard's step text).
struct CalibrationKindInfo {
  CalibrationKind kind;
  const char* name;
  const char* what;
};
const std::vector<CalibrationKindInfo>& calibration_kinds();
const CalibrationKindInfo& calibration_info(CalibrationKind kind);
std::optional<CalibrationKind> parse_calibration_kind(const std::string& name);

// What a user may choose beyond the slave (calibrate's options; their
// defaults from the parameter set: the temperature, the expected resonance).
struct CalibrationSettings {
  std::string cantilever;  // "" : the rig file's name
  calibration::SpringOptions spring;
  calibration::StageOptions stage;
};
CalibrationSettings default_calibration_settings(const physics::Params& params);

// The slave of a calibration: `params` must outlive it (the simulator reads them).
std::unique_ptr<CliSlave> open_calibration_slave(const SlaveOptions& slave, const physics::Params& params,
                                                 CalibrationKind kind);
// The same from a command's options (a conflict is its usage error).
std::unique_ptr<CliSlave> open_calibration_slave(const Args& args, const physics::Params& params, CalibrationKind kind);

// A calibration done: the JSON object (calibration, slave, cantilever,
// date, the value and its uncertainty, data), the rig with the new values
// and the keys they are saved under, and the procedure's own result.
struct CalibrationOutcome {
  CalibrationKind kind = CalibrationKind::deflection;
  json::Value result;
  haptics::RigConfig rig;
  std::vector<std::string> keys;
  std::optional<calibration::DeflectionCalibration> deflection;
  std::optional<calibration::SpringCalibration> spring;
  std::optional<calibration::StageCalibration> stage;
  int stage_repeats = 0;   // the steps averaged
  // spring-constant: the fitted band of the spectrum and the fit over it
  std::vector<double> band_frequency_Hz, band_psd_V2_per_Hz, band_fit_V2_per_Hz;
  double procedure_s = 0;  // the slave's time it took
};

// Runs `kind` on the slave. `stop` turning true interrupts it (InputError
// "interrupted ..."); `clock_s` (when set) follows the slave's time. Any
// failure is an InputError naming why, the slave left to its own safety.
CalibrationOutcome run_calibration(CalibrationKind kind, CliSlave& slave, const physics::Params& params,
                                   const CalibrationSettings& settings, const std::atomic<bool>* stop = nullptr,
                                   std::atomic<double>* clock_s = nullptr);

// The thesis' figures the stage is compared with (Fig. 3.17: 25 ms xy, 20 ms z).
extern const double kThesisSettlingTime_s[3];

// The data and the fit, as --plot draws them.
std::vector<edge::PlotPanel> calibration_panels(const CalibrationOutcome& outcome);

// Writes the calibration file: this calibration's keys, and the other keys
// `path` already holds (checked as a calibration first); the old file stays
// whole if writing fails. telenano::InputError / FileError.
void save_calibration(const std::string& path, const CalibrationOutcome& outcome);

// --save's file: ?cal=FILE, else RIG.cal.json beside a rig file of the
// user's own (the slave applies it by itself); nullopt for a shipped rig or
// the simulator (give a file instead).
std::optional<std::string> calibration_save_path(const CliSlave& slave);

}  // namespace telenano::app
