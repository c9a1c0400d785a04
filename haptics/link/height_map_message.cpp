#include "haptics/link/height_map_message.hpp"

#include <cmath>
#include <cstring>

#include "physics/core/error.hpp"
#include "physics/core/json.hpp"

namespace telenano::link {

std::string encode_height_map(const core::HeightMap& map) {
  json::Value h;
  h["xres"] = map.xres;
  h["yres"] = map.yres;
  h["xreal_m"] = map.xreal_m;
  h["yreal_m"] = map.yreal_m;
  h["xoff_m"] = map.xoff_m;
  h["yoff_m"] = map.yoff_m;
  h["z_unit"] = map.z_unit;
  std::string out = h.dump() + "\n";
  const std::size_t head = out.size();
  out.resize(head + 8 * map.data.size());
  for (std::size_t i = 0; i < map.data.size(); ++i) {
    std::uint64_t bits;
    std::memcpy(&bits, &map.data[i], 8);
    for (int b = 0; b < 8; ++b) out[head + 8 * i + b] = static_cast<char>((bits >> (8 * b)) & 0xff);
  }
  return out;
}

core::HeightMap decode_height_map(const std::string& body) {
  const auto newline = body.find('\n');
  if (newline == std::string::npos || newline > 4096) throw InputError("image message: no header line");
  const json::Value h = json::parse(std::string_view(body).substr(0, newline), "image message");
  auto number = [&](const char* key) {
    const json::Value* v = h.find(key);
    if (!v || !v->is_number() || !std::isfinite(v->as_number())) throw InputError(std::string("image message: no '") + key + "'");
    return v->as_number();
  };
  const double xres = number("xres"), yres = number("yres");
  if (!(xres >= 1 && yres >= 1 && xres <= 65536 && yres <= 65536 && xres == std::floor(xres) && yres == std::floor(yres)))
    throw InputError("image message: xres, yres out of range");
  const std::size_t count = std::size_t(xres) * std::size_t(yres);
  if (body.size() - newline - 1 != 8 * count) throw InputError("image message: the heights do not match xres x yres");
  core::HeightMap map(int(xres), int(yres), number("xreal_m"), number("yreal_m"));
  map.xoff_m = number("xoff_m");
  map.yoff_m = number("yoff_m");
  if (const json::Value* u = h.find("z_unit"); u && u->is_string()) map.z_unit = u->as_string();
  const auto* p = reinterpret_cast<const unsigned char*>(body.data() + newline + 1);
  for (std::size_t i = 0; i < count; ++i) {
    std::uint64_t bits = 0;
    for (int b = 7; b >= 0; --b) bits = bits << 8 | p[8 * i + b];
    std::memcpy(&map.data[i], &bits, 8);
  }
  map.validate();
  return map;
}

}  // namespace telenano::link
