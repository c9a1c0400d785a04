// The task rig a master asks a task-serve for (docs/network.md "Assembling
// across the link"): the session set-up's simulator request, so that the
// slave's end builds the same virtual rig (app/tasks/task_rig.hpp) and
// camera the master would in one process — the parameter set by name and
// its overrides, the particles, the substrate, the tip's start, the seed,
// the camera's angles.
//   {"task_rig": {"preset", "set", "rig_set", "particles": [[x, y, r], ...],
//    "substrate": [a, bx, by], "tip_over_sample_m": [x, y],
//    "camera_rad": [phi, gamma], "seed": "HEX"}}
// Seeds travel as hex text (a JSON number holds 53 bits, a seed 64).
#pragma once

#include <cstdint>
#include <string>

#include "app/tasks/assembly_session.hpp"
#include "app/vision/om_camera.hpp"
#include "physics/core/json.hpp"

namespace telenano::taskserve {

struct TaskRigNames {
  std::string preset;   // the nominal set, by name (the slave loads it)
  std::string set;      // --set overrides ("" none)
  std::string rig_set;  // --rig-set: the rig's true set differs by these ("" none)
};

json::Value task_rig_request(const tasks::AssemblySetup& setup, const TaskRigNames& names);

// The slave's end's reading: the rig's configuration and its camera.
// telenano::InputError naming the key for a request that is not one.
struct TaskRigRequest {
  tasks::VirtualRigConfig rig;
  vision::OmCamera camera;
  std::uint64_t seed = 1;
};
TaskRigRequest parse_task_rig_request(const json::Value& simulator);
bool is_task_rig_request(const json::Value& simulator);

std::string seed_text(std::uint64_t seed);
std::uint64_t parse_seed(const json::Value* v, const char* what);

}  // namespace telenano::taskserve
