// `telenano calibrate deflection|spring-constant|stage --slave S [-o cal.json]
// [--save] [--plot PNG]`: the calibrations of a new cantilever and the stage
// (haptics/calibration/calibrations.hpp, docs/rig.md), one JSON object with
// the value, its uncertainty and the data it came from; saved as a
// calibration file (rig keys, the date and the cantilever's name) that the
// slave applies (?cal=FILE, or RIG.cal.json beside the rig file by itself).
#include <chrono>
#include <cstdio>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "app/cli/cli_args.hpp"
#include "app/cli/commands.hpp"
#include "app/cli/params_cli.hpp"
#include "app/cli/slave_cli.hpp"
#include "app/cli/stop_signals.hpp"
#include "app/edge/assets.hpp"
#include "app/edge/line_plot.hpp"
#include "haptics/calibration/calibrations.hpp"
#include "haptics/slaves/daq_rig_slave.hpp"
#include "physics/core/error.hpp"
#include "physics/core/file_write.hpp"
#include "physics/core/json_fields.hpp"
#include "physics/core/utc_time.hpp"

namespace telenano::app {

namespace {

// Four significant digits, for the plots' titles.
std::string short_number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.4g", x);
  return buf;
}

// The members of the JSON object, in its order (docs/rig.md): the value and
// its uncertainty, then under "data" what it came from.
using calibration::AxisStep;
using calibration::DeflectionCalibration;
using calibration::SpringCalibration;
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

// Writes the calibration: this one's keys, and the earlier calibrations'
// other keys from what `path` already holds (checked as a calibration).
void save(const std::string& path, const haptics::RigConfig& rig, const std::vector<std::string>& keys) {
  json::Value doc = haptics::calibration_document(rig, keys, core::utc_now());
  if (std::filesystem::exists(path)) {
    const json::Value old = json::parse_file(path);
    haptics::RigConfig check = rig;
    haptics::apply_calibration(check, old, path);
    if (const json::Value* v = old.find("values"))
      for (const auto& [k, value] : v->as_object())
        if (std::find(keys.begin(), keys.end(), k) == keys.end()) doc["values"][k] = value;
  }
  core::OutputFile file(path);  // the old calibration stays whole if this fails (docs/files.md)
  file.write(doc.dump_pretty() + "\n");
  file.commit();
}

}  // namespace

int cmd_calibrate(const Argv& argv) {
  Args args("telenano calibrate", "deflection|spring-constant|stage --slave S [-o cal.json] [--save] [--plot PNG]",
            "Calibrate a new cantilever or the stage on any slave (docs/rig.md):\n"
            "  deflection       S and V_off of Eq. 3.2 from an approach-retract on a hard surface (Fig. 3.5)\n"
            "  spring-constant  k_c by the thermal-noise method (Hutter & Bechhoefer 1993) with the first mode's\n"
            "                   share 0.971 of a rectangular beam's deflection (Butt & Jaschke 1995); uses S\n"
            "  stage            a step on each axis: 2 % settling time and overshoot (Fig. 3.17: 25 ms xy, 20 ms z)\n"
            "Prints one JSON object: the value (k_c_N_per_m, S_m_per_V, V_off_V, per-axis settling_time_s and\n"
            "overshoot), its uncertainty and the data it came from. -o FILE saves a calibration file (rig keys,\n"
            "the date and the cantilever's name; merged with what FILE holds), --save saves it as RIG.cal.json\n"
            "beside the rig file, which the slave then applies by itself (or ?cal=FILE on --slave).\n"
            "The default slave is the in-process Nano Simulator with its thermal noise on.");
  args.positional("KIND", "deflection | spring-constant | stage");
  add_slave_options(args);
  add_param_options(args);
  args.output("FILE", "save the calibration file here");
  args.flag("--save", "save it as RIG.cal.json beside the slave's rig file");
  args.option("--plot", "FILE.png", "draw the data and the fit")
      .option("--cantilever", "NAME", "the cantilever's name (default: the rig file's)")
      .option("--rate-hz", "R", "spring-constant: sampling rate (default: 1e6, a DAQ board's fastest)")
      .option("--samples", "N", "spring-constant: samples (default 1048576)")
      .option("--temperature-K", "T", "spring-constant: the cantilever's temperature (default: the set's temperature_K)")
      .option("--step-m", "D", "stage: step size (default 0.5e-6, Fig. 3.17)")
      .option("--repeats", "N", "stage: steps there and back, averaged (default 8)");
  if (!args.parse(argv)) return 0;
  const std::string kind = args.positional_at(0);
  if (kind != "deflection" && kind != "spring-constant" && kind != "stage")
    args.fail("unknown calibration '" + kind + "' (expected deflection, spring-constant or stage)");
  const physics::Params params = has_param_source(args) ? params_from_args(args)
                                                        : physics::load_params(edge::preset_path("thesis-6.7.1"), param_overrides(args));
  haptics::NanoSimulatorOptions sim;
  sim.initial_gap_m = 1e-6;
  sim.contact_model = params.interaction.contact_model;
  sim.thermal_noise = true;
  auto slave = open_cli_slave(args, params, sim, kind == "stage" ? 1.0 : 0.0);
  haptics::RigConfig rig = rig_for(*slave, params);
  if (auto name = args.opt_str("--cantilever")) rig.cantilever_name = *name;
  haptics::SlaveDevice& device = slave->device();
  const bool simulated = device.specs().simulated;
  haptics::ProcedureClock clock(device, kind == "stage" && simulated ? 2e-4 : 1e-3);
  clock.set_stop_flag(&stop_on_signals());

  json::Value out;
  out["calibration"] = kind;
  out["slave"] = slave_kind_name(slave->spec.kind);
  out["cantilever"] = rig.cantilever_name;
  out["date"] = core::utc_now();
  std::vector<std::string> keys = {"cantilever_name"};
  std::vector<edge::PlotPanel> panels;
  if (kind == "deflection") {
    const calibration::DeflectionCalibration c = calibration::calibrate_deflection(device, clock, rig);
    json::put(out, c, kDeflectionFields);
    out["data"] = json::object(c, kDeflectionDataFields);
    rig.bridge.sensitivity_m_per_V = c.S_m_per_V;
    rig.bridge.offset_V = c.V_off_V;
    keys.insert(keys.end(), {"deflection_sensitivity_m_per_V", "bridge_offset_V"});
    std::vector<double> z_um;
    for (double z : c.z_m) z_um.push_back((z - c.approach.contact_z_m) * 1e6);
    panels.push_back({"approach-retract on a hard surface (Fig. 3.5): S = " + short_number(c.S_m_per_V * 1e9) + " nm/V",
                      "z - contact [um]", "[V]", {{z_um, c.deflection_V, "deflection V(z)", 0x1f77b4}}});
  } else if (kind == "spring-constant") {
    calibration::SpringOptions o;
    o.temperature_K = args.number("--temperature-K", params.environment.temperature_K, 1, 1000);
    o.rate_hz = args.number("--rate-hz", 1e6, 1e3, 1e8);
    o.samples = static_cast<std::size_t>(args.integer("--samples", 1 << 20, 4096, 1 << 22));
    o.expected_resonance_Hz = params.cantilever.resonance_Hz;
    const calibration::SpringCalibration c = calibration::calibrate_spring_constant(device, clock, rig, o);
    json::put(out, c, kSpringFields);
    json::Value d = json::object(c, kSpringDataFields);
    std::vector<double> f, p, m;
    for (std::size_t k = 0; k < c.spectrum.psd.size(); ++k) {
      const double fk = c.spectrum.frequency_Hz[k];
      if (fk < c.fit.band_lo_Hz || fk > c.fit.band_hi_Hz) continue;
      f.push_back(fk);
      p.push_back(c.spectrum.psd[k]);
      const double dd = fk * fk - c.fit.f0_Hz * c.fit.f0_Hz, e = fk * c.fit.f0_Hz / c.fit.quality_factor;
      m.push_back(c.fit.amplitude / (dd * dd + e * e) + c.fit.floor);
    }
    d["frequency_Hz"] = json::to_value(f);
    d["psd_V2_per_Hz"] = json::to_value(p);
    out["data"] = d;
    rig.k_c_N_per_m = c.k_c_N_per_m;
    keys.push_back("cantilever_stiffness_N_per_m");
    std::vector<double> fk, lp, lm;
    for (std::size_t i = 0; i < f.size(); ++i)
      fk.push_back(f[i] * 1e-3), lp.push_back(std::log10(p[i])), lm.push_back(std::log10(m[i]));
    panels.push_back({"thermal noise of the free cantilever: k_c = " + short_number(c.k_c_N_per_m) + " N/m (log10 PSD, V^2/Hz)",
                      "f [kHz]", "",
                      {{fk, lp, "measured", 0x1f77b4, false, true}, {fk, lm, "fit", 0xd62728}}});
  } else {
    calibration::StageOptions o;
    o.step_m = args.number("--step-m", 0.5e-6, 10e-9, 10e-6);
    o.repeats = static_cast<int>(args.integer("--repeats", 8, 1, 100));
    const calibration::StageCalibration c = calibration::calibrate_stage(device, clock, rig, o);
    const char* names[3] = {"x", "y", "z"};
    const double thesis[3] = {25e-3, 25e-3, 20e-3};
    edge::PlotPanel panel{"stage steps (Fig. 3.17), averaged over " + std::to_string(o.repeats), "t [ms]", "[um]", {}};
    const unsigned colours[3] = {0x1f77b4, 0x2ca02c, 0xd62728};
    for (int a = 0; a < 3; ++a) {
      const calibration::AxisStep& s = c.axes[std::size_t(a)];
      json::Value v = json::object(s, kAxisFields);
      v["thesis_settling_time_s"] = thesis[a];
      json::put(v, s, kAxisDataFields);
      out[names[a]] = v;
      rig.axes[std::size_t(a)].settling_time_s = s.settling_time_s;
      rig.axes[std::size_t(a)].overshoot = s.overshoot;
      keys.push_back(std::string(names[a]) + "_settling_time_s");
      keys.push_back(std::string(names[a]) + "_overshoot");
      std::vector<double> t_ms, x_um;
      for (std::size_t i = 0; i < s.t_s.size(); ++i) t_ms.push_back(s.t_s[i] * 1e3), x_um.push_back(s.position_m[i] * 1e6);
      panel.series.push_back({t_ms, x_um, names[a], colours[a]});
    }
    panels.push_back(panel);
  }
  out["status"] = slave_json(device.status());
  // Save: -o FILE, and/or --save beside the rig file.
  json::Array saved;
  if (auto path = args.opt_str("--output")) save(*path, rig, keys), saved.emplace_back(*path);
  if (args.has("--save")) {
    if (!slave->opened.has_rig || slave->spec.shipped_rig) {
      if (slave->spec.calibration.empty())
        args.fail("--save needs a rig file of your own (comedi:RIG.json, ?rig=) or ?cal=FILE: give -o FILE instead");
    }
    const std::string path = slave->spec.calibration.empty() ? haptics::calibration_path_for(slave->spec.rig_path)
                                                             : slave->spec.calibration;
    save(path, rig, keys);
    saved.emplace_back(path);
  }
  out["saved"] = json::Value(saved);
  if (auto plot = args.opt_str("--plot")) edge::write_plot_png(*plot, panels);
  std::cout << out.dump() << "\n";
  return 0;
}

}  // namespace telenano::app
