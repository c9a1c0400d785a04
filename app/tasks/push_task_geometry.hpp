// The geometry of the automatic push (task T3, thesis Sec. 7.5.2, Fig. 7.12,
// Steps 1-11, Eq. 7.16-7.18).
//
// The stage carries the sample under a fixed tip, so every point is a
// position in the world (stage) frame at the stage position of the frozen
// image: the tip M, the particle centre O and the target T (the latter two
// clicked in the image and mapped through the OM frame, Eq. 7.14). "Move
// from A to B" means: move the stage by B - A, which carries what was at A
// to B. In these terms:
//   Eq. 7.16  dx = x_T - x_O, dy = y_T - y_O, theta = atan(|dy|/|dx|),
//             s_x = sign(dx), s_y = sign(dy)
//   Eq. 7.17  P' = M + (s_x R cos theta, s_y R sin theta),  R = R_t + 3 R_a:
//             where the particle must be brought so that the tip stands R
//             behind it, on the side away from T
//   Step 8    from P' toward M until the deflection reaches zeta_set: the
//             contact point P
//   Eq. 7.18  S = P - (s_x dL cos theta, s_y dL sin theta), dL = |T - O|:
//             the stage moves dL against the push, so the particle, held
//             by the tip, travels dL over the sample towards T
//   Step 11   back to the frozen frame's stage position: the particle is
//             then seen at T.
// (s_x, s_y) (cos theta, sin theta) is the unit vector from O to T; sign(0)
// is taken as +1 (the printed dx/|dx| is undefined there, and the cosine or
// sine it multiplies is 0). The angles are computed in the world frame, not
// in pixels, so that a rotated or mirrored camera (Eq. 7.14) does not bend
// the push.
#pragma once

#include <Eigen/Core>

namespace telenano::tasks {

struct PushTaskGeometry {
  Eigen::Vector2d delta_m{0, 0};      // (dx, dy), Eq. 7.16
  double theta_rad = 0;               // Eq. 7.16
  double sign_x = 1, sign_y = 1;      // s_x, s_y, Eq. 7.16
  Eigen::Vector2d direction{1, 0};    // unit vector O -> T
  double length_m = 0;                // dL, Eq. 7.18
  double approach_radius_m = 0;       // R = R_t + 3 R_a, Eq. 7.17
  Eigen::Vector2d approach_point_m{0, 0};  // P', Eq. 7.17
};

// Steps 1-3. InputError when O and T coincide or a radius is not positive.
PushTaskGeometry push_task_geometry(const Eigen::Vector2d& tip_M, const Eigen::Vector2d& particle_O,
                                    const Eigen::Vector2d& target_T, double tip_radius_m, double particle_radius_m);

// Eq. 7.18: the stage end point S for the contact point P found in Step 8.
Eigen::Vector2d push_end_point(const PushTaskGeometry& g, const Eigen::Vector2d& contact_P);

}  // namespace telenano::tasks
