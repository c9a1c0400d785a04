// The named pushing sets and sweeps (physics/pushing/push_sets.hpp).
#include "physics/pushing/push_sets.hpp"

#include <array>

namespace telenano::physics {

namespace {

// docs/pushing.md Sec. 6 says why each behaves as it does.
constexpr std::array kSets{
    PushSet{"thesis-7.5.4", "", "rolling"},
    PushSet{"sliding",
            "friction_static_tip_particle=0.8,friction_kinetic_tip_particle=0.8,"
            "friction_static_particle_substrate=0.1,friction_kinetic_particle_substrate=0.07",
            "sliding"},
    PushSet{"stick-slip",
            "friction_static_tip_particle=0.8,friction_kinetic_tip_particle=0.8,"
            "friction_static_particle_substrate=0.15,friction_kinetic_particle_substrate=0.05,"
            "friction_slip_weakening_distance_m=1e-9",
            "stick-slip"},
    PushSet{"rolling", "friction_static_tip_particle=0.2,friction_kinetic_tip_particle=0.2,particle_out_of_roundness=0.002",
            "rolling"},
};

// docs/pushing.md Sec. 7 (Fig. 7.18 with mu_as^k = 0.07 held).
constexpr std::array kSweeps{
    PushSweep{"7.16", "cantilever_tilt_deg", 5, 30, 11, "sliding", ""},
    PushSweep{"7.17", "push_contact_angle_deg", 10, 70, 13, "sliding", ""},
    PushSweep{"7.18", "friction_static_particle_substrate", 0.07, 0.7, 10, "sliding", ""},
    PushSweep{"7.19", "particle_radius_m", 0.25e-6, 2e-6, 8, "sliding", ""},
};

}  // namespace

std::span<const PushSet> push_sets() { return kSets; }

const PushSet* find_push_set(std::string_view name) {
  for (const PushSet& s : kSets)
    if (s.name == name) return &s;
  return nullptr;
}

std::span<const PushSweep> push_sweeps() { return kSweeps; }

double push_sweep_value(const PushSweep& sweep, int i) noexcept {
  return sweep.points > 1 ? sweep.from + (sweep.to - sweep.from) * i / (sweep.points - 1) : sweep.from;
}

}  // namespace telenano::physics
