// The project's own tip and cantilever meshes (assets/meshes, made by
// make_meshes.py) load through assimp with the sizes the issue asks for.
#include <gtest/gtest.h>

#include <cmath>

#include "app/edge/mesh_loader.hpp"
#include "physics/core/error.hpp"

using namespace telenano;

TEST(Meshes, TipIsAPyramidThreeAndAHalfMicronsTallWithA25nmApex) {
  const auto meshes = edge::load_tip_meshes();
  float lo[3], hi[3];
  meshes.tip.bounds(lo, hi);
  EXPECT_NEAR(lo[2], 0.0, 1e-12);  // apex at the origin
  EXPECT_NEAR(hi[2], 3.5e-6, 1e-9);
  EXPECT_GE(hi[2], 3e-6);
  EXPECT_LE(hi[2], 4e-6);
  // Apex radius: at 10 nm above the apex, a 25 nm sphere is sqrt(2·25·10 - 10²) = 20 nm wide (radius).
  double widest = 0;
  for (std::size_t i = 0; i < meshes.tip.positions.size(); i += 3)
    if (std::abs(meshes.tip.positions[i + 2] - 10e-9f) < 3e-9f)
      widest = std::max(widest, std::hypot(double(meshes.tip.positions[i]), double(meshes.tip.positions[i + 1])));
  EXPECT_NEAR(widest, 20e-9, 3e-9);
  EXPECT_EQ(meshes.tip.normals.size(), meshes.tip.positions.size());
  EXPECT_GT(meshes.tip.indices.size(), 300u);
}

TEST(Meshes, CantileverBeamIs225MicronsLong) {
  const auto meshes = edge::load_tip_meshes();
  float lo[3], hi[3];
  meshes.cantilever.bounds(lo, hi);
  EXPECT_NEAR(hi[1] - lo[1], 225e-6, 1e-9);
  EXPECT_GE(hi[1] - lo[1], 100e-6);
  EXPECT_LE(hi[1] - lo[1], 400e-6);
  EXPECT_NEAR(hi[0] - lo[0], 40e-6, 1e-9);
  EXPECT_NEAR(lo[2], 3.5e-6, 1e-9);  // on the tip's base
}

TEST(Meshes, UnreadableFileIsAFileError) {
  EXPECT_THROW(edge::load_mesh("/nonexistent/tip.obj"), FileError);
}
