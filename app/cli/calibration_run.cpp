#include "app/cli/calibration_run.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "app/edge/assets.hpp"
#include "physics/core/error.hpp"
#include "physics/core/file_write.hpp"
#include "physics/core/json_fields.hpp"
#include "physics/core/utc_time.hpp"

namespace telenano::app {

using calibration::AxisStep;
using calibration::DeflectionCalibration;
using calibration::SpringCalibration;

const double kThesisSettlingTime_s[3] = {25e-3, 25e-3, 20e-3};

namespace {

const char* const kAxisNames[3] = {"x", "y", "z"};

// Four significant digits, for the plots' titles.
std::string short_number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.4g", x);
  return buf;
}

// The members of the JSON object, in its order (docs/rig.md): the value and
// its uncertainty, then under "data" what it came from.
const json::Fields<DeflectionCalibration> kDeflectionFields = {
    TELENANO_JSON_MEMBERS(DeflectionCalibration, S_m_per_V, S_uncertainty_m_per_V, V_off_V)};
const json::Fields<DeflectionCalibration> kDeflectionDataFields = {
    TELENANO_JSON_MEMBERS(DeflectionCalibration, free_V, slope_V_per_m, rms_residual_m, points_used),
    json::field("contact_z_m", &DeflectionCalibration::approach, &haptics::ApproachResult::contact_z_m),
    TELENANO_JSON_MEMBERS(DeflectionCalibration, z_m, deflection_V)};
const json::Fields<SpringCalibration> kSpringFields = {
    TELENANO_JSON_MEMBERS(SpringCalibration, k_c_N_per_m, k_c_uncertainty_N_per_m)};
const json::Fields<SpringCalibration> kSpringDataFields = {
    json::field("f_r_Hz", &SpringCalibration::fit, &calibration::ResonanceFit::f0_Hz),
    json::field("quality_factor", &SpringCalibration::fit, &calibration::ResonanceFit::quality_factor),
    json::field("mode_variance_V2", &SpringCalibration::fit, &calibration::ResonanceFit::mode_variance),
    json::field("floor_V2_per_Hz", &SpringCalibration::fit, &calibration::ResonanceFit::floor),
    TELENANO_JSON_MEMBERS(SpringCalibration, S_m_per_V, temperature_K, rate_hz, samples),
    json::field("segments", &SpringCalibration::spectrum, &calibration::Spectrum::segments),
    json::field("chi2_per_dof", &SpringCalibration::fit, &calibration::ResonanceFit::chi2_per_dof)};
const json::Fields<AxisStep> kAxisFields = {
    TELENANO_JSON_MEMBERS(AxisStep, settling_time_s, overshoot, step_m, final_error_m, noise_pp_m)};
const json::Fields<AxisStep> kAxisDataFields = {TELENANO_JSON_MEMBERS(AxisStep, t_s, position_m)};

// The rig a calibration reads its constants from: the slave's rig file, or
// for the in-process simulator the shipped DAQ rig with the set's k_c, S, G1, G2.
haptics::RigConfig rig_for(const CliSlave& slave, const physics::Params& params) {
  if (slave.opened.has_rig) return slave.opened.rig;
  const std::string path = edge::assets_dir() + "/rigs/thesis-daq-sim.json";
  haptics::RigConfig rig = haptics::rig_from_json(json::parse_file(path), path);
  rig.name = "sim";
  rig.k_c_N_per_m = params.cantilever.stiffness_N_per_m;
  rig.bridge.sensitivity_m_per_V = params.electronics.sensitivity_m_per_V;
  rig.bridge.gain_1 = params.electronics.gain_1;
  rig.bridge.gain_2 = params.electronics.gain_2;
  rig.bridge.offset_V = params.electronics.offset_V;
  rig.bridge.amplifier_limit_V = params.electronics.saturation_V;
  return rig;
}

void deflection(CalibrationOutcome& out, haptics::SlaveDevice& device, haptics::ProcedureClock& clock) {
  const DeflectionCalibration c = calibration::calibrate_deflection(device, clock, out.rig);
  json::put(out.result, c, kDeflectionFields);
  out.result["data"] = json::object(c, kDeflectionDataFields);
  out.rig.bridge.sensitivity_m_per_V = c.S_m_per_V;
  out.rig.bridge.offset_V = c.V_off_V;
  out.keys.insert(out.keys.end(), {"deflection_sensitivity_m_per_V", "bridge_offset_V"});
  out.deflection = c;
}

void spring(CalibrationOutcome& out, haptics::SlaveDevice& device, haptics::ProcedureClock& clock,
            const calibration::SpringOptions& o) {
  const SpringCalibration c = calibration::calibrate_spring_constant(device, clock, out.rig, o);
  json::put(out.result, c, kSpringFields);
  json::Value d = json::object(c, kSpringDataFields);
  // The fitted band of the spectrum, and the fitted oscillator over it.
  for (std::size_t k = 0; k < c.spectrum.psd.size(); ++k) {
    const double fk = c.spectrum.frequency_Hz[k];
    if (fk < c.fit.band_lo_Hz || fk > c.fit.band_hi_Hz) continue;
    out.band_frequency_Hz.push_back(fk);
    out.band_psd_V2_per_Hz.push_back(c.spectrum.psd[k]);
    const double dd = fk * fk - c.fit.f0_Hz * c.fit.f0_Hz, e = fk * c.fit.f0_Hz / c.fit.quality_factor;
    out.band_fit_V2_per_Hz.push_back(c.fit.amplitude / (dd * dd + e * e) + c.fit.floor);
  }
  d["frequency_Hz"] = json::to_value(out.band_frequency_Hz);
  d["psd_V2_per_Hz"] = json::to_value(out.band_psd_V2_per_Hz);
  out.result["data"] = d;
  out.rig.k_c_N_per_m = c.k_c_N_per_m;
  out.keys.push_back("cantilever_stiffness_N_per_m");
  out.spring = c;
}

void stage(CalibrationOutcome& out, haptics::SlaveDevice& device, haptics::ProcedureClock& clock,
           const calibration::StageOptions& o) {
  const calibration::StageCalibration c = calibration::calibrate_stage(device, clock, out.rig, o);
  for (std::size_t a = 0; a < 3; ++a) {
    const AxisStep& s = c.axes[a];
    json::Value v = json::object(s, kAxisFields);
    v["thesis_settling_time_s"] = kThesisSettlingTime_s[a];
    json::put(v, s, kAxisDataFields);
    out.result[kAxisNames[a]] = v;
    out.rig.axes[a].settling_time_s = s.settling_time_s;
    out.rig.axes[a].overshoot = s.overshoot;
    out.keys.push_back(std::string(kAxisNames[a]) + "_settling_time_s");
    out.keys.push_back(std::string(kAxisNames[a]) + "_overshoot");
  }
  out.stage = c;
  out.stage_repeats = o.repeats;
}

}  // namespace

// ---- The kinds -----------------------------------------------------------------------

const std::vector<CalibrationKindInfo>& calibration_kinds() {
  static const std::vector<CalibrationKindInfo> kinds = {
      {CalibrationKind::deflection, "deflection",
       "S and V_off of Eq. 3.2 from an approach-retract on a hard surface (Fig. 3.5)"},
      {CalibrationKind::spring_constant, "spring-constant",
       "k_c by the thermal-noise method (Hutter & Bechhoefer 1993) with the first mode's share 0.971 of a "
       "rectangular beam's deflection (Butt & Jaschke 1995); uses S"},
      {CalibrationKind::stage, "stage", "a step on each axis: 2 % settling time and overshoot (Fig. 3.17: 25 ms xy, 20 ms z)"},
  };
  return kinds;
}

const CalibrationKindInfo& calibration_info(CalibrationKind kind) {
  for (const auto& k : calibration_kinds())
    if (k.kind == kind) return k;
  return calibration_kinds().front();
}

std::optional<CalibrationKind> parse_calibration_kind(const std::string& name) {
  for (const auto& k : calibration_kinds())
    if (name == k.name) return k.kind;
  return std::nullopt;
}

CalibrationSettings default_calibration_settings(const physics::Params& params) {
  CalibrationSettings s;
  s.spring.temperature_K = params.environment.temperature_K;
  s.spring.expected_resonance_Hz = params.cantilever.resonance_Hz;
  return s;
}

// ---- The slave ----------------------------------------------------------------------------

namespace {
haptics::NanoSimulatorOptions calibration_sim(const physics::Params& params) {
  haptics::NanoSimulatorOptions sim;
  sim.initial_gap_m = 1e-6;
  sim.contact_model = params.interaction.contact_model;
  sim.thermal_noise = true;
  return sim;
}
// The stage's steps need the stage's own speed: the slave's slew limit lifted.
double calibration_slew(CalibrationKind kind) { return kind == CalibrationKind::stage ? 1.0 : 0.0; }
}  // namespace

std::unique_ptr<CliSlave> open_calibration_slave(const SlaveOptions& slave, const physics::Params& params,
                                                 CalibrationKind kind) {
  return open_cli_slave(slave, params, calibration_sim(params), calibration_slew(kind));
}

std::unique_ptr<CliSlave> open_calibration_slave(const Args& args, const physics::Params& params, CalibrationKind kind) {
  return open_cli_slave(args, params, calibration_sim(params), calibration_slew(kind));
}

// ---- The run ------------------------------------------------------------------------------

CalibrationOutcome run_calibration(CalibrationKind kind, CliSlave& slave, const physics::Params& params,
                                   const CalibrationSettings& settings, const std::atomic<bool>* stop,
                                   std::atomic<double>* clock_s) {
  CalibrationOutcome out;
  out.kind = kind;
  out.rig = rig_for(slave, params);
  if (!settings.cantilever.empty()) out.rig.cantilever_name = settings.cantilever;
  haptics::SlaveDevice& device = slave.device();
  // The stage's 25 ms settling is read at 0.2 ms on the simulated slaves (as fast as they go).
  haptics::ProcedureClock clock(device, kind == CalibrationKind::stage && device.specs().simulated ? 2e-4 : 1e-3);
  clock.set_stop_flag(stop);
  clock.set_time_out(clock_s);
  out.result["calibration"] = calibration_info(kind).name;
  out.result["slave"] = slave_kind_name(slave.spec.kind);
  out.result["cantilever"] = out.rig.cantilever_name;
  out.result["date"] = core::utc_now();
  out.keys = {"cantilever_name"};
  switch (kind) {
    case CalibrationKind::deflection: deflection(out, device, clock); break;
    case CalibrationKind::spring_constant: spring(out, device, clock, settings.spring); break;
    case CalibrationKind::stage: stage(out, device, clock, settings.stage); break;
  }
  out.procedure_s = clock.now_s();
  return out;
}

// ---- The plot -----------------------------------------------------------------------------

std::vector<edge::PlotPanel> calibration_panels(const CalibrationOutcome& o) {
  std::vector<edge::PlotPanel> panels;
  if (o.deflection) {
    const DeflectionCalibration& c = *o.deflection;
    std::vector<double> z_um;
    for (double z : c.z_m) z_um.push_back((z - c.approach.contact_z_m) * 1e6);
    panels.push_back({"approach-retract on a hard surface (Fig. 3.5): S = " + short_number(c.S_m_per_V * 1e9) + " nm/V",
                      "z - contact [um]", "[V]", {{z_um, c.deflection_V, "deflection V(z)", 0x1f77b4}}});
  }
  if (o.spring) {
    std::vector<double> fk, lp, lm;
    for (std::size_t i = 0; i < o.band_frequency_Hz.size(); ++i)
      fk.push_back(o.band_frequency_Hz[i] * 1e-3), lp.push_back(std::log10(o.band_psd_V2_per_Hz[i])),
          lm.push_back(std::log10(o.band_fit_V2_per_Hz[i]));
    panels.push_back({"thermal noise of the free cantilever: k_c = " + short_number(o.spring->k_c_N_per_m) +
                          " N/m (log10 PSD, V^2/Hz)",
                      "f [kHz]", "", {{fk, lp, "measured", 0x1f77b4, false, true}, {fk, lm, "fit", 0xd62728}}});
  }
  if (o.stage) {
    edge::PlotPanel panel{"stage steps (Fig. 3.17), averaged over " + std::to_string(o.stage_repeats), "t [ms]",
                          "[um]", {}};
    const unsigned colours[3] = {0x1f77b4, 0x2ca02c, 0xd62728};
    for (std::size_t a = 0; a < 3; ++a) {
      const AxisStep& s = o.stage->axes[a];
      std::vector<double> t_ms, x_um;
      for (std::size_t i = 0; i < s.t_s.size(); ++i) t_ms.push_back(s.t_s[i] * 1e3), x_um.push_back(s.position_m[i] * 1e6);
      panel.series.push_back({t_ms, x_um, kAxisNames[a], colours[a]});
    }
    panels.push_back(panel);
  }
  return panels;
}

// ---- Saving -------------------------------------------------------------------------------

void save_calibration(const std::string& path, const CalibrationOutcome& o) {
  json::Value doc = haptics::calibration_document(o.rig, o.keys, core::utc_now());
  if (std::filesystem::exists(path)) {
    const json::Value old = json::parse_file(path);
    haptics::RigConfig check = o.rig;
    haptics::apply_calibration(check, old, path);
    if (const json::Value* v = old.find("values"))
      for (const auto& [k, value] : v->as_object())
        if (std::find(o.keys.begin(), o.keys.end(), k) == o.keys.end()) doc["values"][k] = value;
  }
  core::OutputFile file(path);  // the old calibration stays whole if this fails (docs/files.md)
  file.write(doc.dump_pretty() + "\n");
  file.commit();
}

std::optional<std::string> calibration_save_path(const CliSlave& slave) {
  if (!slave.spec.calibration.empty()) return slave.spec.calibration;
  if (!slave.opened.has_rig || slave.spec.shipped_rig) return std::nullopt;
  return haptics::calibration_path_for(slave.spec.rig_path);
}

}  // namespace telenano::app
