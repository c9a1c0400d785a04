// Triangle meshes: plain data (what the app's assimp loader fills, in
// metres) and their GPU copy. The unit sphere serves the tip ball and the
// particles.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "render/gl.hpp"

namespace telenano::render {

struct MeshData {
  std::string name;
  std::vector<float> positions;         // x,y,z per vertex
  std::vector<float> normals;           // x,y,z per vertex (unit length)
  std::vector<std::uint32_t> indices;   // three per triangle
  std::size_t vertex_count() const { return positions.size() / 3; }
  // Axis-aligned bounds; {0,0,0} for an empty mesh.
  void bounds(float lo[3], float hi[3]) const;
};

// Unit sphere centred on the origin.
MeshData make_sphere(int slices = 40, int stacks = 20);

class GpuMesh {
 public:
  explicit GpuMesh(const MeshData& mesh);
  ~GpuMesh();
  GpuMesh(const GpuMesh&) = delete;
  GpuMesh& operator=(const GpuMesh&) = delete;
  // Bound program: attribute 0 position, 1 normal.
  void draw() const;
  std::size_t triangles() const { return std::size_t(index_count_) / 3; }

 private:
  GLuint vao_ = 0, vbo_ = 0, ibo_ = 0;
  GLsizei index_count_ = 0;
};

}  // namespace telenano::render
