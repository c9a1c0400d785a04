// What the views draw of the live system, as plain data: the tip, its recent
// path and the particles. The haptics loop fills one of these per published
// snapshot (DESIGN.md, "Data flow"); render only reads it. Positions are in
// the sample frame of the height map: x, y in metres, z in metres above the
// map's zero (the same frame and unit as HeightMap values).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

namespace telenano::core {

struct TipState {
  Eigen::Vector3d apex_m = Eigen::Vector3d::Zero();  // the tip's lowest point
  double radius_m = 20e-9;                           // apex radius (Fig. 4.6 draws it as a ball)
  bool in_contact = false;                           // views may highlight it
  bool operator==(const TipState&) const = default;
};

// One past position of the tip; `age_s` is how long ago it was there.
struct TrailPoint {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  double age_s = 0.0;
  bool operator==(const TrailPoint&) const = default;
};

struct ParticleState {
  Eigen::Vector3d center_m = Eigen::Vector3d::Zero();
  double radius_m = 0.0;
  int id = 0;
  bool selected = false;  // e.g. the particle being pushed
  // Drawn in a neutral grey: known to the system but not the operator's
  // (e.g. the pushing mode's particles detected on the image, not picked).
  bool neutral = false;
  bool operator==(const ParticleState&) const = default;
};

struct Scene {
  std::optional<TipState> tip;
  std::vector<TrailPoint> trail;  // oldest first
  double trail_duration_s = 5.0;  // points older than this are not drawn
  std::vector<ParticleState> particles;
  // Field by field (the app redraws its views when the scene differs from
  // the one drawn last).
  bool operator==(const Scene&) const = default;
};

}  // namespace telenano::core
