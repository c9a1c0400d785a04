// Exact tip–sample dilation: the image an ideal AFM tip records over a known
// surface, I(p) = max_v [S(p + v) − T(v)] (ERRATA.md "AFM imaging",
// Villarrubia 1997). The maximum runs over every pixel offset v of the tip's
// footprint, with T evaluated exactly at that offset; samples outside the map
// are not known and take no part. The search is only pruned where it
// provably cannot win, so the result equals the brute-force maximum bit for
// bit (to rounding when a known plane is given).
#pragma once

#include "physics/core/height_map.hpp"
#include "physics/core/height_map_ops.hpp"
#include "physics/imaging/tip_shape.hpp"

namespace telenano::physics {

// `known_plane`: a plane the surface contains (a sample's tilt). It is taken
// out and handled exactly by shearing the tip, T'(v) = T(v) − plane slope·v,
// which keeps the search bounds tight. The result does not depend on it
// (beyond rounding in the last bits). Throws telenano::InputError for a
// non-finite surface or an invalid tip.
core::HeightMap dilate(const core::HeightMap& surface, const TipShape& tip, const core::Plane& known_plane = {});

}  // namespace telenano::physics
