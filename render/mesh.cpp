#include "render/mesh.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace telenano::render {

core::MeshData make_sphere(int slices, int stacks) {
  core::MeshData m;
  m.name = "sphere";
  constexpr double kPi = 3.14159265358979323846;
  for (int j = 0; j <= stacks; ++j) {
    const double theta = kPi * j / stacks;  // from +z down
    for (int i = 0; i <= slices; ++i) {
      const double phi = 2 * kPi * i / slices;
      const float x = float(std::sin(theta) * std::cos(phi)), y = float(std::sin(theta) * std::sin(phi));
      const float z = float(std::cos(theta));
      m.positions.insert(m.positions.end(), {x, y, z});
      m.normals.insert(m.normals.end(), {x, y, z});
    }
  }
  const auto row = std::uint32_t(slices + 1);
  for (std::uint32_t j = 0; j < std::uint32_t(stacks); ++j)
    for (std::uint32_t i = 0; i < std::uint32_t(slices); ++i) {
      const std::uint32_t a = j * row + i, b = a + row;
      m.indices.insert(m.indices.end(), {a, b, a + 1, a + 1, b, b + 1});
    }
  return m;
}

GpuMesh::GpuMesh(const core::MeshData& mesh) {
  if (mesh.positions.size() != mesh.normals.size() || mesh.positions.size() % 3 != 0)
    throw std::runtime_error("mesh " + mesh.name + ": positions and normals disagree");
  std::vector<float> interleaved;
  interleaved.reserve(mesh.positions.size() * 2);
  for (std::size_t i = 0; i < mesh.positions.size(); i += 3) {
    interleaved.insert(interleaved.end(), mesh.positions.begin() + std::ptrdiff_t(i),
                       mesh.positions.begin() + std::ptrdiff_t(i + 3));
    interleaved.insert(interleaved.end(), mesh.normals.begin() + std::ptrdiff_t(i),
                       mesh.normals.begin() + std::ptrdiff_t(i + 3));
  }
  glGenVertexArrays(1, &vao_);
  glGenBuffers(1, &vbo_);
  glGenBuffers(1, &ibo_);
  glBindVertexArray(vao_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(interleaved.size() * sizeof(float)), interleaved.data(), GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), reinterpret_cast<void*>(3 * sizeof(float)));
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo_);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(mesh.indices.size() * sizeof(std::uint32_t)), mesh.indices.data(),
               GL_STATIC_DRAW);
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  index_count_ = GLsizei(mesh.indices.size());
}

GpuMesh::~GpuMesh() {
  glDeleteBuffers(1, &vbo_);
  glDeleteBuffers(1, &ibo_);
  glDeleteVertexArrays(1, &vao_);
}

void GpuMesh::draw() const {
  glBindVertexArray(vao_);
  glDrawElements(GL_TRIANGLES, index_count_, GL_UNSIGNED_INT, nullptr);
  glBindVertexArray(0);
}

}  // namespace telenano::render
