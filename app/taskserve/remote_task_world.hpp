// The master's side of an assembly across the link (assemble --slave
// net://, docs/network.md "Assembling across the link"): the task rig's
// world at the slave's end (served_task_rig.hpp), asked over the session's
// authenticated reliable channel — each OM frame, the AFM scan and the
// truth one request and one answer (the server answers at most
// world_rate_hz a second, one at a time). The pipeline asks between its
// ticks; meanwhile the link thread keeps the heartbeats going and the
// slave holds its last reference.
#pragma once

#include "app/tasks/task_world.hpp"
#include "haptics/link/net_slave.hpp"
#include "physics/core/json.hpp"

namespace telenano::taskserve {

class RemoteTaskWorld final : public tasks::TaskWorld {
 public:
  explicit RemoteTaskWorld(link::NetSlave& slave) : slave_(slave) {}

  tasks::WorldView view() override;
  core::Image om_frame(const std::optional<vision::Roi>& roi, std::uint64_t seed) override;
  // Sphere tips only (the pipeline's tapping image).
  core::HeightMap afm_image(const Eigen::Vector2d& center_m, double size_m, int pixels,
                            const physics::ScanOptions& options) override;
  // The slave's soft limit past this contact z (the slave's frame; its rig file adds its margin).
  void set_soft_limit_past(double contact_z_m);

  // Requests answered and the bytes received with them.
  long requests() const { return requests_; }
  double bytes_received() const { return bytes_; }
  double max_request_s() const { return max_s_; }

 private:
  json::Value ask(const json::Value& request, std::string* bytes = nullptr);

  link::NetSlave& slave_;
  long requests_ = 0;
  double bytes_ = 0, max_s_ = 0;
};

// A view's JSON (the answers' "view"). telenano::InputError when malformed.
tasks::WorldView parse_view(const json::Value& v);

}  // namespace telenano::taskserve
