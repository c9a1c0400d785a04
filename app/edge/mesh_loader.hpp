// Triangle meshes from files (assimp: OBJ, STL, PLY, ...), at the app edge;
// the renderer takes the plain core::MeshData. Units are the file's: the
// project's own meshes (assets/meshes/, made by make_meshes.py) are in metres.
#pragma once

#include <string>

#include "physics/core/mesh_data.hpp"

namespace telenano::edge {

// All meshes of the file merged into one, triangulated, with smooth normals
// where the file has none. telenano::FileError when assimp cannot read it.
core::MeshData load_mesh(const std::string& path);

struct TipMeshes {
  core::MeshData tip, cantilever;
};
// assets_dir()/meshes/tip.obj and cantilever.obj.
TipMeshes load_tip_meshes();

}  // namespace telenano::edge
