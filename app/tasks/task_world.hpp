// The world the task-based pipeline works in (app/tasks/assembly_session.hpp),
// apart from the stage it drives (TaskRig): what the optical microscope sees,
// a scan of the AFM, and the truth a simulation knows (the simulated
// operator's clicks, the report's errors). In one process it is the virtual
// rig itself (LocalTaskWorld); across the link it is the served task rig at
// the slave's end, asked over the reliable channel
// (app/taskserve/remote_task_world.hpp, docs/network.md).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "app/tasks/task_rig.hpp"
#include "app/vision/om_camera.hpp"
#include "physics/core/height_map.hpp"
#include "physics/core/image.hpp"
#include "physics/imaging/afm_imaging.hpp"

namespace telenano::tasks {

// The world's truth at one instant.
struct WorldView {
  double time_s = 0;
  Eigen::Vector2d tip_over_sample_m{0, 0};
  double tip_above_substrate_m = 0;
  Eigen::Vector3d stage_true_m = Eigen::Vector3d::Zero();
  std::vector<RigParticle> particles;  // sample frame
};

class TaskWorld {
 public:
  virtual ~TaskWorld() = default;
  virtual WorldView view() = 0;
  // What the camera sees now (its noise from `seed`).
  virtual core::Image om_frame(const std::optional<vision::Roi>& roi, std::uint64_t seed) = 0;
  // An AFM image of a square region, as the particles lie now.
  virtual core::HeightMap afm_image(const Eigen::Vector2d& center_m, double size_m, int pixels,
                                    const physics::ScanOptions& options) = 0;
};

// The virtual rig in this process, seen by `camera`.
class LocalTaskWorld final : public TaskWorld {
 public:
  LocalTaskWorld(VirtualTaskRig& rig, const vision::OmCamera& camera) : rig_(rig), camera_(camera) {}
  WorldView view() override;
  core::Image om_frame(const std::optional<vision::Roi>& roi, std::uint64_t seed) override {
    return vision::render_om_frame(camera_, rig_.tip_over_sample_m(), rig_.particle_states(), roi, seed);
  }
  core::HeightMap afm_image(const Eigen::Vector2d& center_m, double size_m, int pixels,
                            const physics::ScanOptions& options) override {
    return rig_.afm_image(center_m, size_m, pixels, options);
  }

 private:
  VirtualTaskRig& rig_;
  vision::OmCamera camera_;
};

// The view of a virtual rig (LocalTaskWorld's, and the served rig's).
WorldView view_of(const VirtualTaskRig& rig);

}  // namespace telenano::tasks
