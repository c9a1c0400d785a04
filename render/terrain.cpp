#include "render/terrain.hpp"

#include "render/mipmap.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>

namespace telenano::render {

Terrain::Terrain() {
  glGenTextures(1, &texture_);
  glGenTextures(1, &gradient_texture_);
  glGenTextures(1, &max_texture_);
  glGenVertexArrays(1, &vao_);
  glGenVertexArrays(1, &naive_vao_);
  glGenVertexArrays(1, &wall_vao_);
  glGenBuffers(1, &instance_vbo_);
  glGenBuffers(1, &wall_vbo_);
  build_patch();
}

Terrain::~Terrain() {
  const GLuint textures[] = {texture_, gradient_texture_, max_texture_};
  glDeleteTextures(3, textures);
  const GLuint arrays[] = {vao_, naive_vao_, wall_vao_};
  glDeleteVertexArrays(3, arrays);
  const GLuint buffers[] = {patch_ibo_, instance_vbo_, wall_vbo_, naive_vbo_, naive_ibo_};
  glDeleteBuffers(5, buffers);
}

void Terrain::upload(const std::vector<float>& heights, int xres, int yres) {
  if (xres < 2 || yres < 2 || heights.size() != std::size_t(xres) * std::size_t(yres))
    throw std::runtime_error("terrain: need at least 2x2 heights, got " + std::to_string(xres) + "x" +
                             std::to_string(yres));
  GLint max_size = 0;
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_size);
  if (xres > max_size || yres > max_size)
    throw std::runtime_error("terrain: " + std::to_string(xres) + "x" + std::to_string(yres) +
                             " exceeds the GL texture limit " + std::to_string(max_size) +
                             " (resample the map first)");
  xres_ = xres;
  yres_ = yres;
  glBindTexture(GL_TEXTURE_2D, texture_);
  upload_mipmapped(GL_R32F, GL_RED, heights, xres, yres, 1);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  check_gl("Terrain::upload texture");
  // The ray march's crossing test (read with texelFetch, no filtering).
  glBindTexture(GL_TEXTURE_2D, max_texture_);
  max_levels_ = upload_max_pyramid(heights, xres, yres);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST_MIPMAP_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  check_gl("Terrain::upload maximum pyramid");
  upload_gradients(heights);
  build_levels(heights);
  if (naive_ibo_) {
    const GLuint buffers[] = {naive_vbo_, naive_ibo_};
    glDeleteBuffers(2, buffers);
    naive_vbo_ = naive_ibo_ = 0;
  }
  build_walls();
}

// Node errors, level by level: a node of level k is an 8x8 patch of stride
// 2^k; its error is the largest |ẑ - patch| over the samples it covers, with
// the same clamped vertices and diagonal as the vertex shader and the patch
// index buffer.
void Terrain::build_levels(const std::vector<float>& h) {
  const auto z = [&](int c, int r) { return h[std::size_t(r) * std::size_t(xres_) + std::size_t(c)]; };
  const int cells = std::max(xres_ - 1, yres_ - 1);
  levels_.clear();
  for (int k = 0;; ++k) {
    Level L;
    L.size = kPatchCells << k;
    L.nx = (xres_ - 1 + L.size - 1) / L.size;
    L.ny = (yres_ - 1 + L.size - 1) / L.size;
    const std::size_t n = std::size_t(L.nx) * std::size_t(L.ny);
    L.error.assign(n, 0.f);
    L.zmin.assign(n, 1.f);
    L.zmax.assign(n, 0.f);
    const int stride = 1 << k;
    for (int j = 0; j < L.ny; ++j)
      for (int i = 0; i < L.nx; ++i) {
        const std::size_t id = std::size_t(j) * std::size_t(L.nx) + std::size_t(i);
        const int col0 = i * L.size, row0 = j * L.size;
        const int col1 = std::min(col0 + L.size, xres_ - 1), row1 = std::min(row0 + L.size, yres_ - 1);
        float worst = 0.f, lo = 1.f, hi = 0.f;
        for (int r = row0; r <= row1; ++r) {
          const int m = std::min((r - row0) / stride, kPatchCells - 1);
          const int y0 = row0 + m * stride, y1 = std::min(y0 + stride, yres_ - 1);
          const float fy = y1 > y0 ? float(r - y0) / float(y1 - y0) : 0.f;
          for (int c = col0; c <= col1; ++c) {
            const float zc = z(c, r);
            lo = std::min(lo, zc);
            hi = std::max(hi, zc);
            if (stride == 1) continue;
            const int mx = std::min((c - col0) / stride, kPatchCells - 1);
            const int x0 = col0 + mx * stride, x1 = std::min(x0 + stride, xres_ - 1);
            const float fx = x1 > x0 ? float(c - x0) / float(x1 - x0) : 0.f;
            const float z00 = z(x0, y0), z10 = z(x1, y0), z01 = z(x0, y1), z11 = z(x1, y1);
            const float approx = fx >= fy ? z00 + fx * (z10 - z00) + fy * (z11 - z10)
                                          : z00 + fy * (z01 - z00) + fx * (z11 - z01);
            worst = std::max(worst, std::abs(zc - approx));
          }
        }
        L.error[id] = worst;
        L.zmin[id] = lo;
        L.zmax[id] = hi;
      }
    levels_.push_back(std::move(L));
    if ((kPatchCells << k) >= cells) break;
  }
}

// The patch: a 9x9 vertex grid (vertex id = row * 9 + col), two triangles
// per cell split along (0,0)-(1,1), counter-clockwise seen from above (rows
// run towards graphics -y). Per-instance attributes place and size it.
void Terrain::build_patch() {
  const int row = kPatchCells + 1;
  std::vector<std::uint16_t> idx;
  for (int j = 0; j < kPatchCells; ++j)
    for (int i = 0; i < kPatchCells; ++i) {
      const auto v00 = std::uint16_t(j * row + i), v10 = std::uint16_t(v00 + 1);
      const auto v01 = std::uint16_t(v00 + row), v11 = std::uint16_t(v01 + 1);
      idx.insert(idx.end(), {v00, v11, v10, v00, v01, v11});
    }
  patch_index_count_ = int(idx.size());
  glBindVertexArray(vao_);
  glGenBuffers(1, &patch_ibo_);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, patch_ibo_);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(idx.size() * sizeof(std::uint16_t)), idx.data(), GL_STATIC_DRAW);
  glBindBuffer(GL_ARRAY_BUFFER, instance_vbo_);
  const auto stride = GLsizei(sizeof(Instance));
  glEnableVertexAttribArray(1);
  glVertexAttribIPointer(1, 4, GL_INT, stride, reinterpret_cast<void*>(offsetof(Instance, col0)));
  glVertexAttribDivisor(1, 1);
  glEnableVertexAttribArray(2);
  glVertexAttribIPointer(2, 4, GL_INT, stride, reinterpret_cast<void*>(offsetof(Instance, left)));
  glVertexAttribDivisor(2, 1);
  glEnableVertexAttribArray(3);
  glVertexAttribPointer(3, 1, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(offsetof(Instance, search_error)));
  glVertexAttribDivisor(3, 1);
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
}

// The naive reference: the whole map as one full-resolution indexed mesh,
// every vertex (col, row, ẑ) stored in a buffer (heights read back from the
// texture, so no CPU copy is kept for it).
void Terrain::build_naive_mesh() {
  if (std::size_t(xres_) * std::size_t(yres_) > std::size_t(2048) * 2048)
    throw std::runtime_error("terrain: the naive full-resolution mesh is limited to 2048x2048 samples");
  std::vector<float> h(std::size_t(xres_) * std::size_t(yres_));
  glBindTexture(GL_TEXTURE_2D, texture_);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glGetTexImage(GL_TEXTURE_2D, 0, GL_RED, GL_FLOAT, h.data());
  std::vector<float> vertices;
  vertices.reserve(h.size() * 4);
  for (int r = 0; r < yres_; ++r)
    for (int c = 0; c < xres_; ++c)
      vertices.insert(vertices.end(), {float(c), float(r), h[std::size_t(r) * std::size_t(xres_) + std::size_t(c)], 0.f});
  std::vector<std::uint32_t> idx;
  idx.reserve(std::size_t(xres_ - 1) * std::size_t(yres_ - 1) * 6);
  for (int j = 0; j + 1 < yres_; ++j)
    for (int i = 0; i + 1 < xres_; ++i) {
      const auto v00 = std::uint32_t(j * xres_ + i), v10 = v00 + 1;
      const auto v01 = std::uint32_t(v00 + std::uint32_t(xres_)), v11 = v01 + 1;
      idx.insert(idx.end(), {v00, v11, v10, v00, v01, v11});
    }
  glGenBuffers(1, &naive_vbo_);
  glGenBuffers(1, &naive_ibo_);
  glBindVertexArray(naive_vao_);
  glBindBuffer(GL_ARRAY_BUFFER, naive_vbo_);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(vertices.size() * sizeof(float)), vertices.data(), GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 4, GL_FLOAT, GL_FALSE, 4 * sizeof(float), nullptr);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, naive_ibo_);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(idx.size() * sizeof(std::uint32_t)), idx.data(), GL_STATIC_DRAW);
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  naive_index_count_ = static_cast<long long>(idx.size());
}

// Sobel gradients of ẑ along columns and rows: central differences
// smoothed over the three neighbouring rows (columns) with weights 1-2-1,
// one-sided at the borders.
static std::vector<float> sobel_gradients(const std::vector<float>& h, int xres, int yres) {
  std::vector<float> g(h.size() * 2);
  const auto z = [&](int c, int r) { return h[std::size_t(r) * std::size_t(xres) + std::size_t(c)]; };
  for (int r = 0; r < yres; ++r) {
    const int ru = std::max(r - 1, 0), rd = std::min(r + 1, yres - 1);
    for (int c = 0; c < xres; ++c) {
      const int cl = std::max(c - 1, 0), cr = std::min(c + 1, xres - 1);
      const float dx_u = z(cr, ru) - z(cl, ru), dx_m = z(cr, r) - z(cl, r), dx_d = z(cr, rd) - z(cl, rd);
      const float dy_l = z(cl, rd) - z(cl, ru), dy_m = z(c, rd) - z(c, ru), dy_r = z(cr, rd) - z(cr, ru);
      const std::size_t k = (std::size_t(r) * std::size_t(xres) + std::size_t(c)) * 2;
      g[k] = (0.25f * dx_u + 0.5f * dx_m + 0.25f * dx_d) / float(std::max(cr - cl, 1));
      g[k + 1] = (0.25f * dy_l + 0.5f * dy_m + 0.25f * dy_r) / float(std::max(rd - ru, 1));
    }
  }
  return g;
}

// The gradients the fragment shader reads (one look-up gives the
// full-resolution normal whatever grid the geometry uses). Steep flanks
// sampled on a grid are staircases: a particle's circular wall steps from
// row to row, and the Sobel gradient there turns from sample to sample, so
// the wall's shading breaks into stripes. Where the slope is steep (from
// 0.02 to 0.1 of the height range per sample, blended in) the gradient is
// averaged with binomial weights over 17x17 samples (a Gaussian of two
// samples); gentle ground keeps its own. Only the rows near steep samples
// pay for the (separable) average, so a map of mostly flat ground loads
// about as fast.
void Terrain::upload_gradients(const std::vector<float>& heights) {
  const std::vector<float> local = sobel_gradients(heights, xres_, yres_);
  std::vector<float> g = local;
  constexpr int kRadius = 8;
  float weight[2 * kRadius + 1];
  for (int k = 0; k <= 2 * kRadius; ++k) {  // C(16, k) / 2^16
    double c = 1;
    for (int j = 0; j < k; ++j) c = c * double(2 * kRadius - j) / double(j + 1);
    weight[k] = float(c / 65536.0);
  }
  const auto at = [&](int c, int r) { return (std::size_t(r) * std::size_t(xres_) + std::size_t(c)) * 2; };
  // The blend weight of each sample (0 on gentle ground), and which rows
  // hold a steep sample.
  const std::size_t w_cols = std::size_t(xres_);
  std::vector<float> blend(heights.size(), 0.f);
  std::vector<char> row_steep(std::size_t(yres_), 0);
  for (std::size_t i = 0; i < blend.size(); ++i) {
    const float slope = std::sqrt(local[2 * i] * local[2 * i] + local[2 * i + 1] * local[2 * i + 1]);
    blend[i] = std::clamp((slope - 0.02f) / 0.08f, 0.f, 1.f);
    if (blend[i] > 0.f) row_steep[i / w_cols] = 1;
  }
  // The 17x17 binomial average is separable: the row sums first, on the
  // rows within kRadius of a steep row, then the column sums, row by row, on
  // the steep rows (the same products in the same order as the 2-D sum).
  const auto near_steep_row = [&](int r) {
    for (int rr = std::max(r - kRadius, 0); rr <= std::min(r + kRadius, yres_ - 1); ++rr)
      if (row_steep[std::size_t(rr)]) return true;
    return false;
  };
  std::vector<float> row_sum(local.size(), 0.f);
  for (int r = 0; r < yres_; ++r) {
    if (!near_steep_row(r)) continue;
    for (int c = 0; c < xres_; ++c) {
      float rx = 0, ry = 0;
      for (int dc = -kRadius; dc <= kRadius; ++dc) {
        const std::size_t q = at(std::clamp(c + dc, 0, xres_ - 1), r);
        rx += weight[dc + kRadius] * local[q];
        ry += weight[dc + kRadius] * local[q + 1];
      }
      row_sum[at(c, r)] = rx;
      row_sum[at(c, r) + 1] = ry;
    }
  }
  std::vector<float> sum(2 * w_cols);
  for (int r = 0; r < yres_; ++r) {
    if (!row_steep[std::size_t(r)]) continue;
    std::fill(sum.begin(), sum.end(), 0.f);
    for (int dr = -kRadius; dr <= kRadius; ++dr) {
      const float* src = &row_sum[at(0, std::clamp(r + dr, 0, yres_ - 1))];
      const float wr = weight[dr + kRadius];
      for (std::size_t i = 0; i < 2 * w_cols; ++i) sum[i] += wr * src[i];
    }
    for (int c = 0; c < xres_; ++c) {
      const std::size_t k = at(c, r);
      const float t = blend[k / 2];
      if (t <= 0.f) continue;
      const float w = t * t * (3.f - 2.f * t);
      g[k] = (1.f - w) * local[k] + w * sum[2 * std::size_t(c)];
      g[k + 1] = (1.f - w) * local[k + 1] + w * sum[2 * std::size_t(c) + 1];
    }
  }
  glBindTexture(GL_TEXTURE_2D, gradient_texture_);
  upload_mipmapped(GL_RG16F, GL_RG, g, xres_, yres_, 2);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  check_gl("Terrain::upload gradients");
}

// Walls: for each border sample a top vertex (at its height) and a bottom
// vertex (at the base); attribute = (col, row, bottom?, outward side).
void Terrain::build_walls() {
  std::vector<float> v;
  const auto add_edge = [&](int c0, int r0, int dc, int dr, int count, float side) {
    for (int k = 0; k + 1 < count; ++k) {
      const float ca = float(c0 + k * dc), ra = float(r0 + k * dr);
      const float cb = float(c0 + (k + 1) * dc), rb = float(r0 + (k + 1) * dr);
      const float quad[6][4] = {{ca, ra, 0, side}, {cb, rb, 0, side}, {cb, rb, 1, side},
                                {ca, ra, 0, side}, {cb, rb, 1, side}, {ca, ra, 1, side}};
      for (const auto& q : quad) v.insert(v.end(), q, q + 4);
    }
  };
  add_edge(0, 0, 1, 0, xres_, 2.f);              // top row: graphics +y side
  add_edge(0, yres_ - 1, 1, 0, xres_, 3.f);      // bottom row: graphics -y side
  add_edge(0, 0, 0, 1, yres_, 0.f);              // left column: -x side
  add_edge(xres_ - 1, 0, 0, 1, yres_, 1.f);      // right column: +x side
  wall_vertex_count_ = int(v.size() / 4);
  glBindVertexArray(wall_vao_);
  glBindBuffer(GL_ARRAY_BUFFER, wall_vbo_);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(v.size() * sizeof(float)), v.data(), GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 4, GL_FLOAT, GL_FALSE, 4 * sizeof(float), nullptr);
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
}

namespace {

// The six frustum planes (a,b,c,d with inside a·x+b·y+c·z+d >= 0) of a
// view-projection matrix (Gribb & Hartmann).
std::array<Eigen::Vector4f, 6> frustum_planes(const Eigen::Matrix4f& m) {
  std::array<Eigen::Vector4f, 6> p;
  for (int i = 0; i < 3; ++i) {
    p[std::size_t(2 * i)] = m.row(3).transpose() + m.row(i).transpose();
    p[std::size_t(2 * i + 1)] = m.row(3).transpose() - m.row(i).transpose();
  }
  return p;
}

bool box_outside(const std::array<Eigen::Vector4f, 6>& planes, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) {
  for (const auto& p : planes) {
    // The box corner farthest along the plane normal.
    const Eigen::Vector3f v(p.x() >= 0 ? hi.x() : lo.x(), p.y() >= 0 ? hi.y() : lo.y(), p.z() >= 0 ? hi.z() : lo.z());
    if (p.head<3>().dot(v) + p.w() < 0) return true;
  }
  return false;
}

}  // namespace

TerrainDrawStats Terrain::draw(Program& program, const Frame& f) {
  TerrainDrawStats stats;
  if (empty()) return stats;
  if (f.naive) {
    if (!naive_ibo_) build_naive_mesh();
    program.set("u_mode", 2);
    glBindVertexArray(naive_vao_);
    glDrawElements(GL_TRIANGLES, GLsizei(naive_index_count_), GL_UNSIGNED_INT, nullptr);
    glBindVertexArray(0);
    program.set("u_mode", 0);
    stats.patches = 1;
    stats.triangles = naive_index_count_ / 3;
    return stats;
  }
  // Graphics coordinates of sample indices.
  const double cell_x = 2.0 * f.half_extent.x() / double(xres_ - 1);
  const double cell_y = 2.0 * f.half_extent.y() / double(yres_ - 1);
  const auto gx = [&](int col) { return float(-f.half_extent.x() + col * cell_x); };
  const auto gy = [&](int row) { return float(f.half_extent.y() - row * cell_y); };
  const auto planes = frustum_planes(f.view_projection);
  const Eigen::Vector3f eye = f.eye.cast<float>();
  const double px_scale = f.z_scale;

  // Walk the tree front to back; choose nodes.
  struct Node {
    int level, i, j;
  };
  const int bx = (xres_ - 1 + kPatchCells - 1) / kPatchCells, by = (yres_ - 1 + kPatchCells - 1) / kPatchCells;
  leaf_stride_.assign(std::size_t(bx) * std::size_t(by), 0);
  leaf_error_.assign(leaf_stride_.size(), 0.f);
  std::vector<float>& leaf_error = leaf_error_;
  const double cell_units = std::max(cell_x, cell_y);
  instances_.clear();
  std::vector<Node> stack;
  const Level& top = levels_.back();
  for (int j = top.ny - 1; j >= 0; --j)
    for (int i = top.nx - 1; i >= 0; --i) stack.push_back({int(levels_.size()) - 1, i, j});
  while (!stack.empty()) {
    const Node n = stack.back();
    stack.pop_back();
    const Level& L = levels_[std::size_t(n.level)];
    const std::size_t id = std::size_t(n.j) * std::size_t(L.nx) + std::size_t(n.i);
    const int col0 = n.i * L.size, row0 = n.j * L.size;
    const int col1 = std::min(col0 + L.size, xres_ - 1), row1 = std::min(row0 + L.size, yres_ - 1);
    const Eigen::Vector3f lo(gx(col0), gy(row1), float(f.z_offset + L.zmin[id] * f.z_scale));
    const Eigen::Vector3f hi(gx(col1), gy(row0), float(f.z_offset + L.zmax[id] * f.z_scale));
    if (box_outside(planes, lo, hi)) {
      ++stats.nodes_culled;
      continue;
    }
    const double distance = std::max(double((eye.cwiseMax(lo).cwiseMin(hi) - eye).norm()), 1e-9);
    const double px_per_unit = f.ortho_px_per_unit > 0 ? f.ortho_px_per_unit : f.focal_px / distance;
    const bool sub_pixel = double(1 << n.level) * cell_units * px_per_unit <= f.min_cell_px;
    if (n.level == 0 || sub_pixel || L.error[id] * px_scale * px_per_unit <= f.max_error_px) {
      Instance in{col0, row0, 1 << n.level, 0, 0, 0, 0, 0, float(L.error[id] * f.z_scale)};
      instances_.push_back(in);
      for (int b = row0 / kPatchCells; b < std::min((row0 + L.size) / kPatchCells, by); ++b)
        for (int a = col0 / kPatchCells; a < std::min((col0 + L.size) / kPatchCells, bx); ++a) {
          leaf_stride_[std::size_t(b) * std::size_t(bx) + std::size_t(a)] = in.stride;
          leaf_error[std::size_t(b) * std::size_t(bx) + std::size_t(a)] = L.error[id];
        }
      continue;
    }
    // Children, nearest pushed last so that it is drawn first.
    const Level& C = levels_[std::size_t(n.level - 1)];
    std::array<std::pair<float, Node>, 4> kids;
    int count = 0;
    for (int dj = 0; dj < 2; ++dj)
      for (int di = 0; di < 2; ++di) {
        const int ci = 2 * n.i + di, cj = 2 * n.j + dj;
        if (ci >= C.nx || cj >= C.ny) continue;
        const int c0 = ci * C.size, r0 = cj * C.size;
        const Eigen::Vector3f centre(0.5f * (gx(c0) + gx(std::min(c0 + C.size, xres_ - 1))),
                                     0.5f * (gy(r0) + gy(std::min(r0 + C.size, yres_ - 1))), 0.f);
        kids[std::size_t(count++)] = {(centre - Eigen::Vector3f(eye.x(), eye.y(), 0.f)).squaredNorm(),
                                      Node{n.level - 1, ci, cj}};
      }
    for (int a = 1; a < count; ++a)  // farthest first (at most four: insertion sort)
      for (int b = a; b > 0 && kids[std::size_t(b - 1)].first < kids[std::size_t(b)].first; --b)
        std::swap(kids[std::size_t(b - 1)], kids[std::size_t(b)]);
    for (int k = 0; k < count; ++k) stack.push_back(kids[std::size_t(k)].second);
  }
  // Coarser neighbours across each edge (the block just outside the edge
  // belongs to one node when that node is larger: quadtree alignment).
  for (Instance& in : instances_) {
    const int a = in.col0 / kPatchCells, b = in.row0 / kPatchCells, span = in.stride;  // blocks per side = stride
    const auto nb = [&](int na, int nb_) -> std::pair<int, float> {
      if (na < 0 || nb_ < 0 || na >= bx || nb_ >= by) return {0, 0.f};
      const std::size_t k = std::size_t(nb_) * std::size_t(bx) + std::size_t(na);
      return {leaf_stride_[k], leaf_error[k]};
    };
    const std::pair<int, float> sides[4] = {nb(a - 1, b), nb(a + span, b), nb(a, b - 1), nb(a, b + span)};
    std::int32_t* out[4] = {&in.left, &in.right, &in.top, &in.bottom};
    for (int s = 0; s < 4; ++s)
      if (sides[s].first > in.stride) {
        *out[s] = sides[s].first;
        in.search_error = std::max(in.search_error, float(sides[s].second * f.z_scale));
      }
  }
  program.set("u_mode", 0);
  glBindVertexArray(vao_);
  glBindBuffer(GL_ARRAY_BUFFER, instance_vbo_);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(instances_.size() * sizeof(Instance)), instances_.data(), GL_STREAM_DRAW);
  glDrawElementsInstanced(GL_TRIANGLES, patch_index_count_, GL_UNSIGNED_SHORT, nullptr, GLsizei(instances_.size()));
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  stats.patches = int(instances_.size());
  stats.triangles = static_cast<long long>(instances_.size()) * (patch_index_count_ / 3);
  return stats;
}

void Terrain::draw_walls(Program& program) {
  if (empty()) return;
  program.set("u_mode", 1);
  glBindVertexArray(wall_vao_);
  glDrawArrays(GL_TRIANGLES, 0, wall_vertex_count_);
  glBindVertexArray(0);
  program.set("u_mode", 0);
}

}  // namespace telenano::render
