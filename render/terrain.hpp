// The height map as a lit surface on the GPU. The normalized heights ẑ live
// in a float texture (and their gradients in a second one); geometry is
// displaced from it in the vertex shader and the shading (normal, colour) is
// evaluated per fragment from the full-resolution textures.
//
// Level of detail: a quadtree over the map. A node of 8·2^k cells is drawn
// as one 8x8-cell patch of stride 2^k samples; for every node the largest
// vertical deviation between those coarse triangles and the samples they
// skip is precomputed. Each frame the tree is walked from the root, front to
// back; a node is drawn when its deviation, projected at its nearest
// distance from the eye, is below `max_error_px` pixels (or it is a leaf of
// stride 1), otherwise its four children are visited. Nodes outside the view
// frustum are skipped. All chosen patches go out in one instanced draw. Where
// a patch meets a coarser neighbour its edge vertices slide onto the
// neighbour's edge, so the surface has no cracks. Inside a coarse patch the
// fragment shader marches the eye ray through the error band to the
// full-resolution surface (terrain.frag), so colours and normals land where
// the full mesh would put them.
//
// `naive` draws the reference instead: one full-resolution indexed mesh with
// its vertices in a buffer, as a simple renderer would, shaded by the same
// fragment shader.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "physics/core/no_copy.hpp"
#include "render/gl.hpp"
#include "render/shader.hpp"

namespace telenano::render {

struct TerrainDrawStats {
  int patches = 0;         // quadtree nodes drawn (1 for the naive mesh)
  int nodes_culled = 0;    // outside the frustum
  long long triangles = 0;
};

class Terrain : core::NoCopy {
 public:
  static constexpr int kPatchCells = 4;

  Terrain();
  ~Terrain();

  // Normalized heights ẑ ∈ [0,1], row-major, row 0 the map's top row.
  // Throws std::runtime_error when the map exceeds GL_MAX_TEXTURE_SIZE.
  void upload(const std::vector<float>& heights, int xres, int yres);
  bool empty() const { return xres_ < 2 || yres_ < 2; }
  int xres() const { return xres_; }
  int yres() const { return yres_; }
  GLuint height_texture() const { return texture_; }
  // dẑ/dcol, dẑ/drow per sample (central differences), RG16F.
  GLuint gradient_texture() const { return gradient_texture_; }
  // Upper bounds of ẑ per 2^L x 2^L cells, L >= 1, at texture level L - 1
  // (render/mipmap.hpp max_pyramid), R16F: the ray march skips what the ray
  // passes above. max_levels() counts L = 0 (the cells) too.
  GLuint max_texture() const { return max_texture_; }
  int max_levels() const { return max_levels_; }

  // Per-frame inputs: the terrain program is bound by the caller with its
  // lighting and colour uniforms; Terrain sets the geometry inputs.
  struct Frame {
    Eigen::Matrix4f view_projection;
    Eigen::Vector3d eye;            // graphics coordinates
    Eigen::Vector2d half_extent;    // graphics half width/depth of the surface
    double z_scale = 1.0;           // graphics z = z_offset + z_scale·ẑ
    double z_offset = 0.0;
    double focal_px = 1.0;          // perspective: pixels per (size / distance)
    double ortho_px_per_unit = 0.0; // orthographic: pixels per graphics unit
    double max_error_px = 2.0;
    // A node whose cells project smaller than this is drawn whatever its
    // error: finer triangles would be sub-pixel (the LOD's cost follows the
    // screen, not the map).
    double min_cell_px = 1.0;
    bool naive = false;
  };
  TerrainDrawStats draw(Program& program, const Frame& frame);

  // Side walls of the block (from the edge profile down to u_base_z).
  void draw_walls(Program& program);

 private:
  struct Level {
    int size = 0;                  // cells per node side: 8·2^k
    int nx = 0, ny = 0;            // nodes
    std::vector<float> error;      // max vertical deviation of the stride-2^k patch (normalized)
    std::vector<float> zmin, zmax; // normalized height bounds
  };
  struct Instance {
    std::int32_t col0, row0, stride, pad;
    std::int32_t left, right, top, bottom;  // coarser neighbour's stride, 0 if none
    float search_error;                     // graphics units
  };
  void build_levels(const std::vector<float>& heights);
  void build_patch();
  void build_naive_mesh();
  void upload_gradients(const std::vector<float>& heights);
  void build_walls();

  int xres_ = 0, yres_ = 0;
  std::vector<Level> levels_;     // levels_[k]: nodes of stride 2^k
  GLuint texture_ = 0, gradient_texture_ = 0, max_texture_ = 0;
  int max_levels_ = 0;
  GLuint vao_ = 0, patch_ibo_ = 0, instance_vbo_ = 0;
  int patch_index_count_ = 0;
  GLuint naive_vao_ = 0, naive_vbo_ = 0, naive_ibo_ = 0;
  long long naive_index_count_ = 0;
  GLuint wall_vao_ = 0, wall_vbo_ = 0;
  int wall_vertex_count_ = 0;
  std::vector<Instance> instances_;       // per frame
  std::vector<std::int32_t> leaf_stride_; // per frame: stride of the patch covering each 4x4 cell block
  std::vector<float> leaf_error_;         // per frame: that patch's error
};

}  // namespace telenano::render
