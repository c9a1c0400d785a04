// Training mode (no hardware): what one session of the app runs, built from
// a thesis scenario (haptics/session/scenarios.hpp) and the choices made in the UI:
// the parameter set, the virtual linear-motor master with the spring hand
// the mouse moves, the Nano Simulator slave over a virtual sample, the
// controller (VI or FRS) with its gains, the scaling factors and rule.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "haptics/control/scaling.hpp"
#include "haptics/session/scenarios.hpp"
#include "haptics/session/teleop_session.hpp"
#include "physics/core/height_map.hpp"
#include "physics/imaging/virtual_sample.hpp"
#include "physics/params/params.hpp"

namespace telenano::app::gui {

// The scenarios the app offers, in menu order.
const std::vector<std::string>& training_scenarios();  // touch-si, touch-mica, tactile-grating, tactile-qdots

// How alpha_p and alpha_f are chosen (Sec. 5.1.1): the scenario's values
// (the thesis experiment), Goldfarb's structure- and surface-dominated
// rules, the heuristic rule of Eq. 5.3, or typed in.
enum class ScalingRuleKind { scenario, structural, surface, heuristic, custom };
const char* scaling_rule_label(ScalingRuleKind kind);

struct TrainingChoices {
  std::string scenario = "touch-si";
  haptics::ControllerKind controller = haptics::ControllerKind::ForceReflectingServo;
  haptics::VirtualImpedanceGains vi;
  haptics::ForceServoGains frs;
  ScalingRuleKind scaling_rule = ScalingRuleKind::scenario;
  haptics::LinearScaling custom_scaling{4e-3, 2e6};
  physics::ContactModelKind contact_model = physics::ContactModelKind::md;
  double rate_hz = 1000;
  double initial_gap_m = 0;  // 0: the scenario's
};

// The scenario's own choices (controller, gains, scaling, contact model).
TrainingChoices scenario_choices(const std::string& scenario);

struct TrainingSetup {
  haptics::ScenarioSetup scenario;
  physics::Params params;           // the preset with the scenario's overrides and the editor's
  haptics::SessionConfig config;    // ready for LiveSession (config.slave.surface points into *reachable)
  physics::VirtualSample sample;    // the true surface the views show
  std::unique_ptr<core::HeightMap> reachable;  // what the tip apex can reach (the slave's surface)
  haptics::ScalingReport scaling_report;          // the rules of Sec. 5.1.1 for this set
  haptics::LinearScaling scaling;                 // what the session starts with
  double feature_length_m = 0;      // Delta_L of Eq. 5.6 for this sample
  double speed_limit_m_per_s = 0;   // Eq. 5.6: Delta_L f_m
  double tip_x0_m = 0, tip_y0_m = 0;
  bool tactile = false;
};

// Builds the setup. `params` is the parameter set from the editor (already
// holding the scenario's preset and overrides; see scenario_params).
// telenano::InputError for values the session refuses.
TrainingSetup make_training_setup(const TrainingChoices& choices, const physics::Params& params);

// The scenario's preset path and its overrides, for the parameter editor.
std::string scenario_preset(const std::string& scenario);
physics::ParamOverrides scenario_overrides(const std::string& scenario);

// The factors a rule gives for a report (custom and scenario: `fallback`).
haptics::LinearScaling scaling_for_rule(ScalingRuleKind rule, const haptics::ScalingReport& report,
                                        const haptics::LinearScaling& fallback);

}  // namespace telenano::app::gui
