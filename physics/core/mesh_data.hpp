// A triangle mesh as plain data, in the file's units (the project's own
// meshes are in metres): what the edge's assimp loader fills and the
// renderer uploads (render/mesh.hpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace telenano::core {

struct MeshData {
  std::string name;
  std::vector<float> positions;         // x,y,z per vertex
  std::vector<float> normals;           // x,y,z per vertex (unit length)
  std::vector<std::uint32_t> indices;   // three per triangle
  std::size_t vertex_count() const { return positions.size() / 3; }
  // Axis-aligned bounds; {0,0,0} for an empty mesh.
  void bounds(float lo[3], float hi[3]) const;
};

}  // namespace telenano::core
