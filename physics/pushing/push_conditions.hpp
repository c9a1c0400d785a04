// The fixing conditions (thesis Eq. 7.1, 7.2) and the design conditions
// (Eq. 7.6, 7.7, 7.10) for a parameter set: which hold, with the numbers
// and the reason (docs/pushing.md, "Conditions"). Every bound is computed
// from the inputs (ERRATA: 7.7's worked values have their R_a labels
// swapped and assume beta ~ 20 deg; 7.10's printed 3.45 does not follow).
#pragma once

#include <string>
#include <vector>

#include "physics/core/json.hpp"
#include "physics/pushing/push_model.hpp"

namespace telenano::physics {

struct PushCondition {
  std::string name;      // e.g. "7.1_no_lift"
  std::string equation;  // the inequality, in words and symbols
  bool holds = false;
  double lhs = 0, rhs = 0;
  std::string why;       // what it means here, with the numbers
};

std::vector<PushCondition> check_push_conditions(const PushModel& model);

// {"name": {"holds", "lhs", "rhs", "equation", "why"}, ...}
json::Value conditions_json(const std::vector<PushCondition>& conditions);

}  // namespace telenano::physics
