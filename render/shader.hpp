// GLSL programs: compiled from shaders/<name>.vert and shaders/<name>.frag,
// uniform locations cached by name. Compile and link errors throw with the
// file name and the driver's log.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <unordered_map>

#include "physics/core/no_copy.hpp"
#include "render/gl.hpp"

namespace telenano::render {

class Program : core::NoCopy {
 public:
  Program(const std::string& vertex_source, const std::string& fragment_source, const std::string& name);
  ~Program();

  // shaders_dir/<name>.vert + shaders_dir/<name>.frag.
  static std::unique_ptr<Program> from_files(const std::string& shaders_dir, const std::string& name);

  void use() const { glUseProgram(id_); }
  GLint location(const char* uniform);
  void set(const char* uniform, int v) { glUniform1i(location(uniform), v); }
  void set(const char* uniform, float v) { glUniform1f(location(uniform), v); }
  void set(const char* uniform, const Eigen::Vector2f& v) { glUniform2f(location(uniform), v.x(), v.y()); }
  void set(const char* uniform, const Eigen::Vector3f& v) { glUniform3f(location(uniform), v.x(), v.y(), v.z()); }
  void set(const char* uniform, const Eigen::Vector4f& v) {
    glUniform4f(location(uniform), v.x(), v.y(), v.z(), v.w());
  }
  void set(const char* uniform, const Eigen::Matrix4f& m) { glUniformMatrix4fv(location(uniform), 1, GL_FALSE, m.data()); }
  void set(const char* uniform, const Eigen::Matrix3f& m) { glUniformMatrix3fv(location(uniform), 1, GL_FALSE, m.data()); }

 private:
  GLuint id_ = 0;
  std::string name_;
  std::unordered_map<std::string, GLint> locations_;
};

}  // namespace telenano::render
