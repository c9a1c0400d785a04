#include "app/gui/training.hpp"

#include <algorithm>
#include <cmath>

#include "app/edge/assets.hpp"
#include "haptics/devices/linear_motor.hpp"
#include "haptics/session/tactile_surface.hpp"
#include "physics/core/error.hpp"
#include "physics/core/height_map_ops.hpp"

namespace telenano::app::gui {

const std::vector<std::string>& training_scenarios() {
  static const std::vector<std::string> names = {"touch-si", "touch-mica", "tactile-grating", "tactile-qdots"};
  return names;
}

const char* scaling_rule_label(ScalingRuleKind kind) {
  switch (kind) {
    case ScalingRuleKind::scenario: return "thesis experiment";
    case ScalingRuleKind::structural: return "structural: α_f = 1/α_p";
    case ScalingRuleKind::surface: return "surface: α_f = 1/α_p²";
    case ScalingRuleKind::heuristic: return "heuristic (Eq. 5.3)";
    case ScalingRuleKind::custom: return "custom";
  }
  return "?";
}

TrainingChoices scenario_choices(const std::string& name) {
  const haptics::ScenarioSetup s = haptics::scenario_setup(name);
  TrainingChoices c;
  c.scenario = name;
  c.controller = s.controller;
  c.vi = s.vi;
  c.frs = s.frs;
  c.custom_scaling = s.scaling;
  const physics::Params p = physics::load_params(edge::preset_path(s.preset), scenario_overrides(name));
  c.contact_model = p.interaction.contact_model;
  return c;
}

std::string scenario_preset(const std::string& scenario) {
  return edge::preset_path(haptics::scenario_setup(scenario).preset);
}

physics::ParamOverrides scenario_overrides(const std::string& scenario) {
  const haptics::ScenarioSetup s = haptics::scenario_setup(scenario);
  if (s.preset_overrides.empty()) return {};
  return physics::parse_overrides(s.preset_overrides, "scenario " + scenario);
}

haptics::LinearScaling scaling_for_rule(ScalingRuleKind rule, const haptics::ScalingReport& r,
                                        const haptics::LinearScaling& fallback) {
  switch (rule) {
    case ScalingRuleKind::structural: return {r.structural.alpha_p, r.structural.alpha_f};
    case ScalingRuleKind::surface: return {r.surface.alpha_p, r.surface.alpha_f};
    case ScalingRuleKind::heuristic: return {r.heuristic.alpha_p, r.heuristic.alpha_f};
    default: return fallback;
  }
}

namespace {

// The sample each scenario's views show and the slave's tip rides on.
// Tele-touch: a Si grating (touch-si) or the mica lattice (touch-mica), the
// tip over the middle; tactile: the scenario's sample, square for the views.
physics::SampleSpec view_sample(const haptics::ScenarioSetup& s, double& x0, double& y0, double& feature_m) {
  physics::SampleSpec spec;
  if (s.name == "touch-mica") {
    // Wider than the default 8 nm: the 10 nm tip of Table 6.2 should not fill it.
    spec = physics::default_spec(physics::SampleKind::mica);
    spec.xreal_m = spec.yreal_m = 20e-9;
    spec.xres = spec.yres = 200;
    feature_m = spec.mica_period_m;
  } else if (s.name == "tactile-qdots") {
    spec = s.sample;
    spec.xreal_m = spec.yreal_m = 150e-9;
    spec.xres = spec.yres = 192;
    feature_m = 20e-9;
  } else {
    // The grating of the tactile scenario (20 nm steps, 2 um pitch) on a square.
    spec = physics::default_spec(physics::SampleKind::grating);
    spec.xreal_m = spec.yreal_m = 8e-6;
    spec.xres = spec.yres = 256;
    spec.grating_pitch_m = 2e-6;
    spec.grating_step_m = 20e-9;
    feature_m = 1e-6;
  }
  if (s.tactile) {
    x0 = s.scan_x0_m, y0 = s.name == "tactile-qdots" ? s.scan_y_m : 0.5 * spec.yreal_m;
  } else {
    x0 = 0.5 * spec.xreal_m, y0 = 0.5 * spec.yreal_m;
  }
  return spec;
}

}  // namespace

TrainingSetup make_training_setup(const TrainingChoices& c, const physics::Params& params_in) {
  TrainingSetup t;
  t.scenario = haptics::scenario_setup(c.scenario);
  t.tactile = t.scenario.tactile;
  t.params = params_in;
  t.params.interaction.contact_model = c.contact_model;

  // The sample, and the surface the tip apex can reach on it.
  const physics::SampleSpec spec = view_sample(t.scenario, t.tip_x0_m, t.tip_y0_m, t.feature_length_m);
  t.sample = physics::make_sample(spec);
  if (!t.tactile) {
    // Touch on top of a feature (a grating line, a dot): the middle of the
    // highest plateau within a pitch of the centre, along the centre row.
    const core::HeightMap& m = t.sample.surface;
    const int row = std::clamp(int((t.tip_y0_m - m.yoff_m) / m.dy_m()), 0, m.yres - 1);
    const int c0 = std::max(0, int(0.3 * m.xres)), c1 = std::min(m.xres - 1, int(0.7 * m.xres));
    double top = -1e300;
    for (int c = c0; c <= c1; ++c) top = std::max(top, m.at(c, row));
    int first = -1, last = -1;
    for (int c = c0; c <= c1; ++c)
      if (m.at(c, row) >= top - 1e-3 * (top - m.at(c0, row) + 1e-30)) {
        if (first < 0) first = c;
        last = c;
        if (c + 1 <= c1 && m.at(c + 1, row) < top - 1e-3 * (top - m.at(c0, row) + 1e-30)) break;
      }
    if (first >= 0) t.tip_x0_m = m.x_of_col(0.5 * (first + last));
  }
  t.reachable = std::make_unique<core::HeightMap>(
      haptics::reachable_surface(spec, t.params.tip.radius_m, t.params.tip.half_angle_deg));

  // Scaling rules of Sec. 5.1.1 for this cantilever, electronics and stage.
  haptics::SlaveLimits sl = haptics::slave_limits(t.params);
  sl.H_m = c.initial_gap_m > 0 ? c.initial_gap_m : t.scenario.initial_gap_m;
  haptics::MasterLimits ml;
  ml.bandwidth_Hz = haptics::position_loop(t.scenario.master).bandwidth_Hz();
  t.scaling_report = haptics::compute_scaling(sl, ml, t.feature_length_m);
  t.speed_limit_m_per_s = haptics::scan_speed_limit(t.feature_length_m, ml.bandwidth_Hz);
  t.scaling = c.scaling_rule == ScalingRuleKind::scenario ? t.scenario.scaling
                                                          : scaling_for_rule(c.scaling_rule, t.scaling_report, c.custom_scaling);
  if (!(t.scaling.alpha_p > 0 && t.scaling.alpha_f > 0 && std::isfinite(t.scaling.alpha_p) && std::isfinite(t.scaling.alpha_f)))
    throw InputError("scaling factors must be positive and finite");

  // The session.
  haptics::SessionConfig& cfg = t.config;
  cfg.master_kind = haptics::MasterKind::virtual_motor;
  cfg.master = t.scenario.master;
  // A travel the mouse can use: the arm may need more than the Table 4.1
  // range at small alpha_p (the scenario notes say when).
  cfg.controller = c.controller;
  cfg.vi = c.vi;
  cfg.frs = c.frs;
  cfg.scaling = t.scaling;
  cfg.teleop.safety = t.scenario.safety;
  cfg.loop.rate_hz = c.rate_hz;
  cfg.loop.request_fifo = true;
  cfg.slave.contact_model = c.contact_model;
  cfg.slave.initial_gap_m = c.initial_gap_m > 0 ? c.initial_gap_m : t.scenario.initial_gap_m;
  cfg.slave.preload_N = t.scenario.preload_N;
  cfg.slave.surface = t.reachable.get();
  cfg.slave.x0_m = t.tip_x0_m;
  cfg.slave.y0_m = t.tip_y0_m;
  return t;
}

}  // namespace telenano::app::gui
