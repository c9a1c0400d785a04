#include "haptics/link/served_world.hpp"

#include "physics/core/error.hpp"

namespace telenano::link {

WorldAnswer split_world_answer(const std::string& body) {
  const std::size_t eol = body.find('\n');
  if (eol == std::string::npos) throw InputError("world answer: no header line");
  WorldAnswer a;
  a.header = json::parse(body.substr(0, eol), "world answer");
  if (!a.header.is_object()) throw InputError("world answer: the header is not a JSON object");
  a.bytes = body.substr(eol + 1);
  return a;
}

std::string join_world_answer(const json::Value& header, const std::string& bytes) {
  return header.dump() + "\n" + bytes;
}

}  // namespace telenano::link
