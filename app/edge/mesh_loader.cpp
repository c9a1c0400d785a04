#include "app/edge/mesh_loader.hpp"

#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>

#include "app/edge/assets.hpp"
#include "physics/core/error.hpp"
#include "physics/core/file_read.hpp"

namespace telenano::edge {

core::MeshData load_mesh(const std::string& path) {
  core::read_file_head(path, 0);  // a folder, FIFO or device is refused before assimp opens it
  Assimp::Importer importer;
  // Normals are smoothed across edges up to 35°, so a pyramid keeps its
  // edges while its rounded apex stays smooth.
  importer.SetPropertyFloat(AI_CONFIG_PP_GSN_MAX_SMOOTHING_ANGLE, 35.f);
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_GenSmoothNormals | aiProcess_JoinIdenticalVertices |
                aiProcess_PreTransformVertices);
  if (!scene || !scene->HasMeshes()) throw FileError(path, std::string("cannot load mesh: ") + importer.GetErrorString());
  core::MeshData out;
  out.name = path;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    const auto base = std::uint32_t(out.vertex_count());
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D& p = mesh->mVertices[v];
      const aiVector3D n = mesh->HasNormals() ? mesh->mNormals[v] : aiVector3D(0, 0, 1);
      out.positions.insert(out.positions.end(), {float(p.x), float(p.y), float(p.z)});
      out.normals.insert(out.normals.end(), {float(n.x), float(n.y), float(n.z)});
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines
      for (unsigned k = 0; k < 3; ++k) out.indices.push_back(base + face.mIndices[k]);
    }
  }
  if (out.indices.empty()) throw FileError(path, "the mesh has no triangles");
  return out;
}

TipMeshes load_tip_meshes() {
  const std::string dir = assets_dir() + "/meshes/";
  return {load_mesh(dir + "tip.obj"), load_mesh(dir + "cantilever.obj")};
}

}  // namespace telenano::edge
