// `telenano stage-step`: the step response of one piezo-stage axis
// (Sec. 3.5, Eq. 3.7/5.8, Fig. 3.17) as CSV, with its settling time and the
// sensor noise on stdout as JSON.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <vector>

#include "app/cli/cli_args.hpp"
#include "app/cli/commands.hpp"
#include "app/cli/params_cli.hpp"
#include "physics/core/error.hpp"
#include "physics/core/file_write.hpp"
#include "physics/core/json.hpp"
#include "physics/params/dynamics_params.hpp"
#include "physics/stage/piezo_stage.hpp"

namespace telenano::app {

int cmd_stage_step(const Argv& argv) {
  Args args("telenano stage-step", "--preset P [options] -o step.csv",
            "Step one axis of the XYZ piezo stage (second-order axis of Eq. 3.7/5.8, closed-loop PI with a\n"
            "notch, LVDT sensor with resolution and noise; or open loop with hysteresis, creep and drift:\n"
            "--set stage_control=open-loop) from 40 um by --step-m and record it at --rate-hz.\n"
            "CSV columns: t_s, reference_m, position_m (actual), measured_m (sensor). JSON: settling_time_s\n"
            "(last time the actual position is outside 2 % of the step around its final value),\n"
            "overshoot_fraction, final_error_m (final position - reference), measured_pp_m (sensor\n"
            "peak-to-peak over the last 40 % of the record).");
  add_param_options(args);
  args.option("--axis", "A", "x, y or z (default x)")
      .option("--step-m", "D", "step size (default 0.5e-6, Fig. 3.17)")
      .option("--duration-s", "T", "record length (default 0.1)")
      .option("--rate-hz", "R", "record (and stepping) rate (default 10000)")
      .option("--seed", "N", "noise seed (default 1)")
      .output("FILE", "CSV file to write");
  if (!args.parse(argv)) return 0;
  if (!args.has("--output")) args.fail("an output file is needed: -o step.csv");
  const physics::Params params = params_from_args(args);
  const std::string axis_name = args.choice("--axis", "x", {"x", "y", "z"});
  const int axis = axis_name == "x" ? 0 : axis_name == "y" ? 1 : 2;
  const double step = args.number("--step-m", 0.5e-6, -50e-6, 50e-6);
  if (step == 0)
    args.fail("--step-m: 0 is no step (the settling time is measured against the step's size); give a non-zero step");
  const double duration = args.number("--duration-s", 0.1, 1e-3, 100);
  const double rate = args.number("--rate-hz", 10000, 10, 1e6);
  const auto seed = static_cast<std::uint64_t>(args.integer("--seed", 1, 0, 1LL << 62));
  const std::size_t n = static_cast<std::size_t>(duration * rate);
  if (n > 5'000'000) args.fail("--duration-s x --rate-hz gives more than 5e6 points");

  physics::PiezoStage stage(physics::piezo_stage_config(params, seed));
  const Eigen::Vector3d start(40e-6, 40e-6, 40e-6);
  stage.reset(start);
  Eigen::Vector3d target = start;
  target[axis] += step;
  std::vector<double> t(n), x(n), m(n);
  for (std::size_t i = 0; i < n; ++i) {
    stage.step(1.0 / rate, target);
    t[i] = (i + 1) / rate;
    x[i] = stage.position_m()[axis];
    m[i] = stage.measured_m()[axis];
  }

  const std::string path = args.str("--output");
  core::OutputFile file(path);
  std::ostream& out = file.stream();
  out << "t_s,reference_m,position_m,measured_m\n";
  for (std::size_t i = 0; i < n; ++i)
    out << json::format_number(t[i]) << ',' << json::format_number(target[axis]) << ','
        << json::format_number(x[i]) << ',' << json::format_number(m[i]) << '\n';
  file.commit();

  const double final_value = x.back();
  double settle = 0, peak = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double e = (x[i] - final_value) * (step < 0 ? -1 : 1);
    peak = std::max(peak, e);
    if (std::abs(x[i] - final_value) > 0.02 * std::abs(step)) settle = t[i];
  }
  const auto tail = m.begin() + static_cast<std::ptrdiff_t>(0.6 * n);
  const auto [lo, hi] = std::minmax_element(tail, m.end());
  json::Value j;
  j["axis"] = axis_name;
  j["settling_time_s"] = settle;
  j["overshoot_fraction"] = step != 0 ? peak / std::abs(step) : 0.0;
  j["final_error_m"] = final_value - target[axis];
  j["measured_pp_m"] = *hi - *lo;
  j["points"] = n;
  j["output"] = path;
  std::cout << j.dump_pretty() << "\n";
  return 0;
}

}  // namespace telenano::app
