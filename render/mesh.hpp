// Triangle meshes: plain data (what the app's assimp loader fills, in
// metres) and their GPU copy. The unit sphere serves the tip ball and the
// particles.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "physics/core/mesh_data.hpp"
#include "physics/core/no_copy.hpp"
#include "render/gl.hpp"

namespace telenano::render {

// Unit sphere centred on the origin.
core::MeshData make_sphere(int slices = 40, int stacks = 20);

class GpuMesh : core::NoCopy {
 public:
  explicit GpuMesh(const core::MeshData& mesh);
  ~GpuMesh();
  // Bound program: attribute 0 position, 1 normal.
  void draw() const;
  std::size_t triangles() const { return std::size_t(index_count_) / 3; }

 private:
  GLuint vao_ = 0, vbo_ = 0, ibo_ = 0;
  GLsizei index_count_ = 0;
};

}  // namespace telenano::render
