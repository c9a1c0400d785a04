// CSV export of a height map: a header row naming each column with its unit,
// then one row per sample (x_m, y_m, z in the channel's unit).
#pragma once

#include <string>

#include "physics/core/height_map.hpp"

namespace telenano::io {

void write_csv(const core::HeightMap& map, const std::string& path);

}  // namespace telenano::io
