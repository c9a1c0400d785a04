// How the exact dilation stays fast (design notes):
//
// 1. Footprint. An offset v with T(v) ≥ range(S) = max S − min S can never
//    beat v = 0 (S(p+v) − T(v) ≤ max S − range = min S ≤ S(p)), so the tip
//    table holds only offsets with T(v) < range: for a 30 nm sphere that is a
//    disc of radius ≤ 30 nm, for a cone the circle where its side rises
//    by the surface's height range.
// 2. Blocks. The map is cut into 8x8 blocks, each with its maximum height.
//    For an output pixel p and a source block b, no sample of b can give more
//    than max(b) − min{T(u − p) : u in b}. The minimum of T over an 8x8 window
//    of offsets is tabulated once (it depends only on the block's offset from
//    p's tile and on p's place in its tile).
// 3. Early exit. For each 8x8 output tile, the source blocks in reach are
//    sorted by their best possible value for any pixel of the tile. Each pixel
//    starts from S(p) (v = 0), walks the list, stops at the first block whose
//    tile bound cannot beat its current best, skips blocks whose pixel bound
//    cannot, and searches the rest exhaustively. On flat ground no block
//    survives; beside a particle only the blocks of the particle do.
// Every skip is a proof that the skipped values are ≤ the current best, so
// the result is the brute-force maximum exactly.
#include "physics/dilation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "physics/error.hpp"

namespace telenano::physics {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kBlock = 8;  // block and tile side, pixels

// A square table over offsets [-half, half]², row-major.
struct OffsetTable {
  int half = 0;
  int side = 1;
  std::vector<double> values;
  OffsetTable(int half_, double fill) : half(half_), side(2 * half_ + 1), values(std::size_t(side) * side, fill) {}
  double& at(int i, int j) { return values[std::size_t(j + half) * side + std::size_t(i + half)]; }
  double at(int i, int j) const { return values[std::size_t(j + half) * side + std::size_t(i + half)]; }
  // Pointer such that row(j)[i] is at(i, j).
  const double* row(int j) const { return values.data() + std::size_t(j + half) * side + half; }
};

struct Candidate {
  double bound;  // best value any pixel of the tile could get from this block
  int block;     // source block index
  int oi, oj;    // block offset from the tile, in blocks
};

}  // namespace

HeightMap dilate(const HeightMap& surface, const TipShape& tip, const Plane& plane) {
  surface.validate();
  tip.validate();
  const int nx = surface.xres, ny = surface.yres;
  const double dx = surface.dx_m(), dy = surface.dy_m();

  // S without the known plane (exact when the plane is zero).
  std::vector<double> s(surface.data.size());
  double smin = kInf, smax = -kInf;
  for (int r = 0; r < ny; ++r)
    for (int c = 0; c < nx; ++c) {
      const double z = surface.at(c, r);
      if (!std::isfinite(z)) throw InputError("dilation: surface '" + surface.title + "' has non-finite samples");
      const double v = z - (plane.a + plane.bx * surface.x_of_col(c) + plane.by * surface.y_of_row(r));
      s[std::size_t(r) * nx + c] = v;
      smin = std::min(smin, v);
      smax = std::max(smax, v);
    }
  const double range = smax - smin;

  // Tip table T'(i,j) = T(|v|) − plane slope·v, +inf where it cannot win (1.).
  const double slope = std::hypot(plane.bx, plane.by);
  const double reach = tip.reach_m(range, slope);
  // One pixel more than the reach, so that rounding never drops the rim.
  const int rx = int(std::min<double>(nx - 1, std::floor(reach / dx) + 1));
  const int ry = int(std::min<double>(ny - 1, std::floor(reach / dy) + 1));
  const int rb = std::max((rx + kBlock - 1) / kBlock, (ry + kBlock - 1) / kBlock);  // reach in blocks
  OffsetTable tip_table(rb * kBlock + kBlock - 1, kInf);
  for (int j = -ry; j <= ry; ++j)
    for (int i = -rx; i <= rx; ++i) {
      const double t = tip.height_at(std::hypot(i * dx, j * dy)) - (plane.bx * i * dx + plane.by * j * dy);
      if (t < range) tip_table.at(i, j) = t;
    }
  tip_table.at(0, 0) = 0;

  // window_min(i,j) = min of the tip table over offsets [i, i+7] x [j, j+7] (2.).
  OffsetTable row_min(tip_table.half, kInf), window_min(tip_table.half, kInf);
  const int lo = -tip_table.half, hi = tip_table.half - kBlock + 1;
  for (int j = -tip_table.half; j <= tip_table.half; ++j)
    for (int i = lo; i <= hi; ++i) {
      double m = kInf;
      for (int k = 0; k < kBlock; ++k) m = std::min(m, tip_table.at(i + k, j));
      row_min.at(i, j) = m;
    }
  for (int j = lo; j <= hi; ++j)
    for (int i = lo; i <= hi; ++i) {
      double m = kInf;
      for (int k = 0; k < kBlock; ++k) m = std::min(m, row_min.at(i, j + k));
      window_min.at(i, j) = m;
    }
  // For a pixel at (qi, qj) in its tile and a block (oi, oj) tiles away, the
  // offsets u − p span [o·8 − q, o·8 − q + 7]: bound = window_min(o·8 − q).
  // tile_min(oi, oj) = the same minimised over the tile's 64 pixels.
  OffsetTable tile_min(rb, kInf);
  for (int oj = -rb; oj <= rb; ++oj)
    for (int oi = -rb; oi <= rb; ++oi) {
      double m = kInf;
      for (int qj = 0; qj < kBlock; ++qj)
        for (int qi = 0; qi < kBlock; ++qi) m = std::min(m, window_min.at(oi * kBlock - qi, oj * kBlock - qj));
      tile_min.at(oi, oj) = m;
    }

  // Block maxima.
  const int nbx = (nx + kBlock - 1) / kBlock, nby = (ny + kBlock - 1) / kBlock;
  std::vector<double> block_max(std::size_t(nbx) * nby, -kInf);
  for (int r = 0; r < ny; ++r)
    for (int c = 0; c < nx; ++c) {
      double& m = block_max[std::size_t(r / kBlock) * nbx + c / kBlock];
      m = std::max(m, s[std::size_t(r) * nx + c]);
    }

  HeightMap out = surface;
  std::vector<Candidate> candidates;
  for (int ty = 0; ty < nby; ++ty)
    for (int tx = 0; tx < nbx; ++tx) {
      const int c0 = tx * kBlock, c1 = std::min(nx, c0 + kBlock);
      const int r0 = ty * kBlock, r1 = std::min(ny, r0 + kBlock);
      // The tile's worst pixel already has S(p); blocks that cannot beat it go.
      double tile_floor = kInf;
      for (int r = r0; r < r1; ++r)
        for (int c = c0; c < c1; ++c) tile_floor = std::min(tile_floor, s[std::size_t(r) * nx + c]);
      candidates.clear();
      for (int oj = -rb; oj <= rb; ++oj) {
        const int by = ty + oj;
        if (by < 0 || by >= nby) continue;
        for (int oi = -rb; oi <= rb; ++oi) {
          const int bx = tx + oi;
          if (bx < 0 || bx >= nbx) continue;
          const int b = by * nbx + bx;
          const double bound = block_max[std::size_t(b)] - tile_min.at(oi, oj);
          if (bound > tile_floor) candidates.push_back({bound, b, oi, oj});
        }
      }
      std::sort(candidates.begin(), candidates.end(),
                [](const Candidate& a, const Candidate& b) { return a.bound > b.bound; });

      // Each pixel of the tile (3.).
      for (int r = r0; r < r1; ++r)
        for (int c = c0; c < c1; ++c) {
          double best = s[std::size_t(r) * nx + c];
          const int qi = c - c0, qj = r - r0;
          for (const Candidate& cand : candidates) {
            if (cand.bound <= best) break;
            if (block_max[std::size_t(cand.block)] - window_min.at(cand.oi * kBlock - qi, cand.oj * kBlock - qj) <=
                best)
              continue;
            const int u0 = (tx + cand.oi) * kBlock, u1 = std::min(nx, u0 + kBlock);
            const int w0 = (ty + cand.oj) * kBlock, w1 = std::min(ny, w0 + kBlock);
            if (u1 - u0 == kBlock) {
              // Full-width block: a column-wise maximum the compiler vectorizes,
              // then the maximum of the 8 columns.
              double column_max[kBlock];
              for (double& m : column_max) m = -kInf;
              for (int w = w0; w < w1; ++w) {
                const double* srow = s.data() + std::size_t(w) * nx + u0;
                const double* trow = tip_table.row(w - r) + (u0 - c);  // trow[k] = T'(u0 + k − c, w − r)
                for (int k = 0; k < kBlock; ++k) {
                  const double v = srow[k] - trow[k];
                  column_max[k] = v > column_max[k] ? v : column_max[k];
                }
              }
              for (double m : column_max) best = m > best ? m : best;
            } else {
              for (int w = w0; w < w1; ++w) {
                const double* srow = s.data() + std::size_t(w) * nx + u0;
                const double* trow = tip_table.row(w - r) + (u0 - c);
                for (int k = 0; k < u1 - u0; ++k) {
                  const double v = srow[k] - trow[k];
                  best = v > best ? v : best;
                }
              }
            }
          }
          out.at(c, r) = best + (plane.a + plane.bx * surface.x_of_col(c) + plane.by * surface.y_of_row(r));
        }
    }
  return out;
}

}  // namespace telenano::physics
