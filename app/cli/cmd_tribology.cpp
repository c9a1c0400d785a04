// `telenano tribology TRACE.csv`: the tribology of Sec. 7.6 from a measured or
// simulated zeta_z(t) trace: its shearing peaks, mu_as^s, f_as* and a*
// (Eq. 7.19-7.21 corrected, and the model's loading curve), and the sliding
// behaviour its shape shows (Fig. 7.25).
#include <cmath>
#include <iostream>
#include <sstream>

#include "app/cli/cli_args.hpp"
#include "app/cli/commands.hpp"
#include "app/cli/params_cli.hpp"
#include "app/edge/assets.hpp"
#include "physics/core/error.hpp"
#include "physics/core/file_read.hpp"
#include "physics/core/json.hpp"
#include "physics/core/json_fields.hpp"
#include "physics/tribology/tribology.hpp"

namespace telenano::app {

namespace {

// A CSV with a header naming t_s and zeta_z_m (any order, other columns
// ignored); every row must give both as numbers.
physics::DeflectionTrace read_trace(const std::string& path) {
  // A push history at 2000 samples per run and far longer traces fit in 256 MiB.
  std::istringstream in(core::read_input_text(path, 256u << 20, "trace"));
  std::string line;
  std::size_t offset = 0;
  if (!std::getline(in, line)) throw FileError(path, 0, "empty file (expected a header with t_s and zeta_z_m)");
  auto split = [](const std::string& s) {
    std::vector<std::string> out;
    std::stringstream ss(s);
    std::string cell;
    while (std::getline(ss, cell, ',')) {
      while (!cell.empty() && (cell.back() == '\r' || cell.back() == ' ')) cell.pop_back();
      while (!cell.empty() && cell.front() == ' ') cell.erase(cell.begin());
      out.push_back(cell);
    }
    return out;
  };
  const std::vector<std::string> header = split(line);
  long t_col = -1, z_col = -1;
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == "t_s") t_col = long(i);
    if (header[i] == "zeta_z_m") z_col = long(i);
  }
  if (t_col < 0 || z_col < 0)
    throw FileError(path, 0, "the header lacks " + std::string(t_col < 0 ? "t_s" : "zeta_z_m") + " (got '" +
                                 line.substr(0, 80) + (line.size() > 80 ? "..." : "") + "')");
  physics::DeflectionTrace t;
  offset += line.size() + 1;
  std::size_t row = 1;
  while (std::getline(in, line)) {
    ++row;
    const std::size_t here = offset;
    offset += line.size() + 1;
    if (line.empty() || line == "\r") continue;
    const std::vector<std::string> cells = split(line);
    const auto need = std::size_t(std::max(t_col, z_col));
    if (cells.size() <= need) throw FileError(path, here, "row " + std::to_string(row) + " has too few columns");
    const auto tv = parse_double(cells[std::size_t(t_col)]), zv = parse_double(cells[std::size_t(z_col)]);
    if (!tv || !zv) throw FileError(path, here, "row " + std::to_string(row) + ": t_s and zeta_z_m must be numbers");
    if (!t.t_s.empty() && !(*tv > t.t_s.back()))
      throw FileError(path, here, "row " + std::to_string(row) + ": t_s must increase");
    t.t_s.push_back(*tv);
    t.zeta_z_m.push_back(*zv);
  }
  if (t.t_s.size() < 3) throw FileError(path, offset, "fewer than 3 samples");
  return t;
}

// The members of the JSON objects, in their order.
const json::Fields<physics::ShearPeak> kPeakFields = {
    TELENANO_JSON_MEMBERS(physics::ShearPeak, t_s, zeta_z_m, deflection_m, drop_m)};
const json::Fields<physics::TribologyEstimate> kClosedFormFields = {TELENANO_JSON_MEMBERS(
    physics::TribologyEstimate, tip_friction_ratio, c_zeta_N_per_m, tip_normal_N, shear_force_N, mu_s, contact_radius_m)};
const json::Fields<physics::TraceFeatures> kFeatureFields = {TELENANO_JSON_MEMBERS(
    physics::TraceFeatures, level_m, noise_m, residual_rms_m, period_s, sine_r2, rise_fraction)};

}  // namespace

int cmd_tribology(const Argv& argv) {
  Args args("telenano tribology", "TRACE.csv [--preset P] [options]",
            "Tribology of the particle-substrate contact from the normal deflection during a push (thesis\n"
            "Sec. 7.6; docs/pushing.md). Reads a CSV whose header names t_s and zeta_z_m (e.g. the output of\n"
            "telenano push), finds the shearing peaks zeta_z* and prints one JSON object: peaks (t_s,\n"
            "zeta_z_m, deflection_m = |zeta_z* - baseline|, drop_m), mu_s_estimate, shear_force_N (f_as*),\n"
            "contact_radius_m (a* = sqrt(f*/(pi kappa)), Eq. 7.20) from the first peak, and behaviour\n"
            "(sliding|stick-slip|rolling) from the shape of the trace after it. The estimate inverts the\n"
            "model's loading curve of the parameter set (default preset thesis-7.5.4); the corrected closed\n"
            "form of Eq. 7.19-7.21 is given beside it.");
  args.positional("TRACE", "CSV file with t_s and zeta_z_m columns");
  add_param_options(args);
  args.option("--tip-friction", "RULE", "tip friction ratio of the closed form: torque-balance (default,\n"
                                         "tau = cos b/(1 + sin b)) or thesis (mu_ta^s, as Eq. 7.19 assumes)");
  if (!args.parse(argv)) return 0;
  const std::string rule = args.choice("--tip-friction", "torque-balance", {"torque-balance", "thesis"});
  const physics::Params params = has_param_source(args)
                                     ? params_from_args(args)
                                     : physics::load_params(edge::preset_path("thesis-7.5.4"), param_overrides(args));
  const physics::PushModel model = physics::make_push_model(params);
  const physics::DeflectionTrace trace = read_trace(args.positional_at(0));
  const auto ratio = rule == "thesis" ? physics::TipFrictionRatio::thesis_static : physics::TipFrictionRatio::torque_balance;
  const physics::TribologyResult r = physics::analyse_trace(model, trace, ratio);

  json::Value out;
  out["peaks"] = json::array(r.peaks, kPeakFields);
  const bool on_curve = r.model_estimate.valid;
  auto value = [&](double curve, double closed) {
    return r.has_peak ? json::Value(on_curve ? curve : closed) : json::Value(nullptr);
  };
  out["mu_s_estimate"] = value(r.model_estimate.mu_s, r.estimate.mu_s);
  out["shear_force_N"] = value(r.model_estimate.shear_force_N, r.estimate.shear_force_N);
  out["contact_radius_m"] = value(r.model_estimate.contact_radius_m, r.estimate.contact_radius_m);
  out["behaviour"] = r.classification.behaviour;
  out["method"] = !r.has_peak ? "none (no shearing peak)" : on_curve ? "loading curve" : "Eq. 7.19-7.21 corrected";
  out["closed_form"] = r.has_peak ? json::object(r.estimate, kClosedFormFields) : json::Value(nullptr);
  out["shape"] = json::object(r.classification.features, kFeatureFields);
  out["reason"] = r.classification.reason;
  out["samples"] = trace.t_s.size();
  std::cout << out.dump_pretty() << "\n";
  return 0;
}

}  // namespace telenano::app
