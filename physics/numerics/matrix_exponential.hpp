// Matrix exponential of small fixed-size matrices (scaling and squaring with
// a [6/6] Padé approximant). Used to step linear(ized) oscillators exactly
// over any time step: the cantilever (Eq. 3.6, 6.8) and the stage axes
// (Eq. 3.7, 5.8). No allocation: fixed-size Eigen matrices only.
#pragma once

#include <Eigen/Core>

namespace telenano::physics {

// exp(A) for a 4x4 matrix, accurate to about 1e-15 relative to ‖exp(A)‖
// for any ‖A‖ (the squarings amplify rounding only as exp(A) itself does).
Eigen::Matrix4d matrix_exponential(const Eigen::Matrix4d& a);

}  // namespace telenano::physics
