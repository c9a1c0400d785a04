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
//    Super-blocks of 8x8 blocks bound whole 64x64 regions the same way, so
//    a tile does not even enumerate the blocks of a region that cannot win.
// 3. Early exit. For each 8x8 output tile, the source blocks in reach are
//    sorted by their best possible value for any pixel of the tile. Each pixel
//    starts from S(p) (v = 0), walks the list, stops at the first block whose
//    tile bound cannot beat its current best, skips blocks whose pixel bound
//    cannot, and searches the rest exhaustively. On flat ground no block
//    survives; beside a particle only the blocks of the particle do.
// Every skip is a proof that the skipped values are ≤ the current best, so
// the result is the brute-force maximum exactly.
#include "physics/imaging/dilation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "physics/core/error.hpp"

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

// min of `t` over the w x w window of offsets starting at (i, j), for
// i, j in [-half, half - w + 1]; +inf elsewhere. Row pass, then an in-place
// column pass (row j only reads rows j..j+w-1, not yet overwritten).
OffsetTable window_min_of(const OffsetTable& t, int w) {
  OffsetTable m(t.half, kInf);
  const int lo = -t.half, hi = t.half - w + 1;
  for (int j = -t.half; j <= t.half; ++j)
    for (int i = lo; i <= hi; ++i) {
      double v = kInf;
      for (int k = 0; k < w; ++k) v = std::min(v, t.at(i + k, j));
      m.at(i, j) = v;
    }
  for (int j = lo; j <= hi; ++j)
    for (int i = lo; i <= hi; ++i) {
      double v = kInf;
      for (int k = 0; k < w; ++k) v = std::min(v, m.at(i, j + k));
      m.at(i, j) = v;
    }
  return m;
}

struct Candidate {
  double bound;  // best value any pixel of the tile could get from this block
  int block;     // source block index
  int oi, oj;    // block offset from the tile, in blocks
};

}  // namespace

core::HeightMap dilate(const core::HeightMap& surface, const TipShape& tip, const core::Plane& plane) {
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
  // Three tables of (2·8·rb + 15)² doubles: refuse what would not fit sensibly.
  if (rb > 255)
    throw InputError("dilation: the tip's footprint spans ±" + std::to_string(std::max(rx, ry)) +
                     " pixels, more than the 2040 supported (use a sharper cone, less tilt or fewer pixels)");
  OffsetTable tip_table(rb * kBlock + kBlock - 1, kInf);
  for (int j = -ry; j <= ry; ++j)
    for (int i = -rx; i <= rx; ++i) {
      const double t = tip.height_at(std::hypot(i * dx, j * dy)) - (plane.bx * i * dx + plane.by * j * dy);
      if (t < range) tip_table.at(i, j) = t;
    }
  tip_table.at(0, 0) = 0;

  // window_min(i,j) = min of the tip table over offsets [i, i+7] x [j, j+7] (2.).
  // For a pixel at (qi, qj) in its tile and a block (oi, oj) tiles away, the
  // offsets u − p span [o·8 − q, o·8 − q + 7]: bound = window_min(o·8 − q).
  const OffsetTable window_min = window_min_of(tip_table, kBlock);
  // tile_min(oi, oj) = the same minimised over the tile's 64 pixels; padded
  // with +inf to ±(rb + 7) for the super-block windows below.
  OffsetTable tile_min(rb + kBlock - 1, kInf);
  for (int oj = -rb; oj <= rb; ++oj)
    for (int oi = -rb; oi <= rb; ++oi) {
      double m = kInf;
      for (int qj = 0; qj < kBlock; ++qj)
        for (int qi = 0; qi < kBlock; ++qi) m = std::min(m, window_min.at(oi * kBlock - qi, oj * kBlock - qj));
      tile_min.at(oi, oj) = m;
    }
  // Super-blocks of 8x8 blocks (64x64 pixels) prune whole regions at once:
  // super_min(i, j) = min of tile_min over block offsets [i, i+7] x [j, j+7].
  const OffsetTable super_min = window_min_of(tile_min, kBlock);

  // Block and super-block maxima.
  const int nbx = (nx + kBlock - 1) / kBlock, nby = (ny + kBlock - 1) / kBlock;
  const int nsx = (nbx + kBlock - 1) / kBlock, nsy = (nby + kBlock - 1) / kBlock;
  std::vector<double> block_max(std::size_t(nbx) * nby, -kInf), super_max(std::size_t(nsx) * nsy, -kInf);
  for (int r = 0; r < ny; ++r)
    for (int c = 0; c < nx; ++c) {
      double& m = block_max[std::size_t(r / kBlock) * nbx + c / kBlock];
      m = std::max(m, s[std::size_t(r) * nx + c]);
    }
  for (int by = 0; by < nby; ++by)
    for (int bx = 0; bx < nbx; ++bx) {
      double& m = super_max[std::size_t(by / kBlock) * nsx + bx / kBlock];
      m = std::max(m, block_max[std::size_t(by) * nbx + bx]);
    }

  core::HeightMap out = surface;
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
      for (int sy = std::max(0, ty - rb) / kBlock; sy <= std::min(nby - 1, ty + rb) / kBlock; ++sy)
        for (int sx = std::max(0, tx - rb) / kBlock; sx <= std::min(nbx - 1, tx + rb) / kBlock; ++sx) {
          const int si = sx * kBlock - tx, sj = sy * kBlock - ty;  // its first block's offset
          if (!(super_max[std::size_t(sy) * nsx + sx] - super_min.at(si, sj) > tile_floor)) continue;
          for (int oj = std::max(sj, -rb); oj <= std::min(sj + kBlock - 1, rb); ++oj) {
            const int by = ty + oj;
            if (by >= nby) break;
            for (int oi = std::max(si, -rb); oi <= std::min(si + kBlock - 1, rb); ++oi) {
              const int bx = tx + oi;
              if (bx >= nbx) break;
              const int b = by * nbx + bx;
              const double bound = block_max[std::size_t(b)] - tile_min.at(oi, oj);
              if (bound > tile_floor) candidates.push_back({bound, b, oi, oj});
            }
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
              // Full-width block (kBlock = 8): eight independent column maxima
              // (the compiler pairs them into vector instructions), then theirs.
              auto max = [](double a, double b) { return a > b ? a : b; };
              double m0 = -kInf, m1 = -kInf, m2 = -kInf, m3 = -kInf, m4 = -kInf, m5 = -kInf, m6 = -kInf, m7 = -kInf;
              for (int w = w0; w < w1; ++w) {
                const double* sr = s.data() + std::size_t(w) * nx + u0;
                const double* tr = tip_table.row(w - r) + (u0 - c);  // tr[k] = T'(u0 + k − c, w − r)
                m0 = max(m0, sr[0] - tr[0]), m1 = max(m1, sr[1] - tr[1]);
                m2 = max(m2, sr[2] - tr[2]), m3 = max(m3, sr[3] - tr[3]);
                m4 = max(m4, sr[4] - tr[4]), m5 = max(m5, sr[5] - tr[5]);
                m6 = max(m6, sr[6] - tr[6]), m7 = max(m7, sr[7] - tr[7]);
              }
              best = max(best, max(max(max(m0, m1), max(m2, m3)), max(max(m4, m5), max(m6, m7))));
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
