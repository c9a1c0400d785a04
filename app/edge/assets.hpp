// Where the project's data files live at run time: parameter presets
// (assets/params), meshes (assets/meshes), fonts; and the GLSL sources
// (shaders/). $TELENANO_ASSETS_DIR / $TELENANO_SHADERS_DIR override the
// folders compiled in (the source tree's).
#pragma once

#include <string>

namespace telenano::edge {

std::string assets_dir();
std::string shaders_dir();
// assets_dir() + "/params/" + name + ".json", after checking that it exists;
// telenano::InputError listing the available presets otherwise.
std::string preset_path(const std::string& name);

}  // namespace telenano::edge
