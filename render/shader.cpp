#include "render/shader.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace telenano::render {

namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read shader " + path + " (is TELENANO_SHADERS_DIR right?)");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

GLuint compile(GLenum type, const std::string& source, const std::string& name) {
  GLuint shader = glCreateShader(type);
  const char* text = source.c_str();
  glShaderSource(shader, 1, &text, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    GLint length = 0;
    glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
    std::vector<char> log(std::size_t(length) + 1);
    glGetShaderInfoLog(shader, length, nullptr, log.data());
    glDeleteShader(shader);
    throw std::runtime_error("shader " + name + (type == GL_VERTEX_SHADER ? ".vert" : ".frag") +
                             " does not compile: " + log.data());
  }
  return shader;
}

}  // namespace

Program::Program(const std::string& vertex_source, const std::string& fragment_source, const std::string& name)
    : name_(name) {
  const GLuint vs = compile(GL_VERTEX_SHADER, vertex_source, name);
  GLuint fs = 0;
  try {
    fs = compile(GL_FRAGMENT_SHADER, fragment_source, name);
  } catch (...) {
    glDeleteShader(vs);
    throw;
  }
  id_ = glCreateProgram();
  glAttachShader(id_, vs);
  glAttachShader(id_, fs);
  glLinkProgram(id_);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(id_, GL_LINK_STATUS, &ok);
  if (!ok) {
    GLint length = 0;
    glGetProgramiv(id_, GL_INFO_LOG_LENGTH, &length);
    std::vector<char> log(std::size_t(length) + 1);
    glGetProgramInfoLog(id_, length, nullptr, log.data());
    glDeleteProgram(id_);
    throw std::runtime_error("shader program " + name + " does not link: " + log.data());
  }
}

Program::~Program() { glDeleteProgram(id_); }

std::unique_ptr<Program> Program::from_files(const std::string& dir, const std::string& name) {
  return std::make_unique<Program>(read_text(dir + "/" + name + ".vert"), read_text(dir + "/" + name + ".frag"), name);
}

GLint Program::location(const char* uniform) {
  auto it = locations_.find(uniform);
  if (it != locations_.end()) return it->second;
  const GLint loc = glGetUniformLocation(id_, uniform);
  locations_.emplace(uniform, loc);
  return loc;
}

}  // namespace telenano::render
