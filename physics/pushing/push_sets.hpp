// The named parameter sets and parameter sweeps of docs/pushing.md
// (Sec. 6: the behaviours; Sec. 7: Figs. 7.16-7.19), each as overrides of
// the preset thesis-7.5.4 (Sec. 7.5.4's simulation set). One table, read by
// `telenano bench push`, the tests that run every set and sweep point, and
// the docs' commands.
#pragma once

#include <span>
#include <string_view>

namespace telenano::physics {

// The preset every set overrides.
inline constexpr std::string_view kPushPreset = "thesis-7.5.4";

struct PushSet {
  std::string_view name;       // "thesis-7.5.4", "sliding", "stick-slip", "rolling"
  std::string_view overrides;  // --set KEY=VALUE,... ("" for the preset)
  std::string_view behaviour;  // the behaviour it shows (docs/pushing.md Sec. 6)
};
std::span<const PushSet> push_sets();
// The set of a name; nullptr if there is none.
const PushSet* find_push_set(std::string_view name);

// A sweep of Figs. 7.16-7.19: `--sweep key=from:to:points` from a set, each
// push `distance_m` of stage travel.
struct PushSweep {
  std::string_view figure;     // "7.16" ...
  std::string_view key;
  double from = 0, to = 0;
  int points = 0;
  std::string_view set;        // the set it starts from
  std::string_view extra;      // further overrides ("" for none)
  double distance_m = 0.5e-6;
};
std::span<const PushSweep> push_sweeps();
// The i-th value of a sweep (linear from `from` to `to`).
double push_sweep_value(const PushSweep& sweep, int i) noexcept;

}  // namespace telenano::physics
