#version 330 core
#extension GL_ARB_texture_gather : enable
// Shading of the height map: the normal comes from the gradients of the
// full-resolution heights at this fragment, so a coarser level of detail
// changes the silhouette only; the colour is the colour map at ẑ. Both are
// mipmapped: where several samples fall in one pixel (a 4096² map on a
// screen) they are averaged instead of aliasing into moiré.
// One light follows the eye (Sec. 4.1: "light source position in accordance
// with eye position"), offset up and left so that relief reads.

uniform sampler2D u_heights;
uniform sampler2D u_colormap;
uniform sampler2D u_gradients;  // dẑ/dcol, dẑ/drow
uniform sampler2D u_max_heights;  // maximum pyramid (render/mipmap.hpp), texelFetch only
uniform ivec2 u_size;
uniform vec2 u_cell;
uniform float u_alpha_z_dz;  // α_z·Δz (Eq. 4.3): graphics z per unit of ẑ
uniform float u_z_offset;
uniform mat4 u_view;
uniform vec3 u_light_view;   // direction towards the light, view space
uniform vec3 u_eye;          // graphics coordinates
uniform int u_march_nodes;    // nodes the ray march visits at most
uniform int u_max_top_level;  // coarsest node level of the march (u_max_heights' levels + 0)

in vec2 v_sample;
in vec3 v_view_pos;
in vec3 v_world_pos;
in float v_height;
flat in int v_side;
flat in float v_search_error;  // largest vertical error of this patch's triangles (0: exact)
flat in float v_stride;        // samples per cell of this patch

out vec4 frag_color;

// Cheap gamma 2 instead of the exact sRGB curve: the fragment shader is the
// fill-rate cost on llvmpipe.
vec3 to_linear(vec3 c) { return c * c; }
vec3 to_srgb(vec3 c) { return sqrt(clamp(c, 0.0, 1.0)); }

// Sample coordinates (col, row) of a graphics point.
vec2 to_sample(vec3 p) {
  return vec2(p.x / u_cell.x + 0.5 * float(u_size.x - 1), -p.y / u_cell.y + 0.5 * float(u_size.y - 1));
}
// A coarse patch's triangles lie within v_search_error (vertically) of the
// full-resolution mesh. Find where the eye ray first crosses that mesh
// inside the band, so that colour, normal and height are those the naive
// mesh shows at this pixel. The ray is followed down the maximum pyramid
// u_max_heights (render/mipmap.hpp): a node whose bound the ray passes above
// is skipped whole, one whose bound it reaches is entered a level finer, and
// at level 0 the ray is cut with the cell's two triangles (split along
// (0,0)-(1,1) as the naive mesh and the patches are). So a map finer than
// the screen costs a few more levels, not more steps, and a cliff inside a
// coarse triangle is found where it is, whatever the pixel's footprint.
// `footprint`: samples per pixel (at least 1); `coarse_n`: the coarse
// triangle's normal (screen derivatives). Returns false when the coarse
// point stays (no crossing in the band, or the march gave up); else the hit
// in sample coordinates (col, row) and its height ẑ.
// Height of the mesh in cell c (texel corners z00..z11) at local (fx, fy).
// The heights at the four corners of cell c: (z00, z10, z01, z11), one
// gather where there is one.
vec4 corners(ivec2 c) {
#ifdef GL_ARB_texture_gather
  vec4 g = textureGather(u_heights, (vec2(c) + 1.0) / vec2(u_size));
  return vec4(g.w, g.z, g.x, g.y);
#else
  return vec4(texelFetch(u_heights, c, 0).r, texelFetch(u_heights, c + ivec2(1, 0), 0).r,
              texelFetch(u_heights, c + ivec2(0, 1), 0).r, texelFetch(u_heights, c + ivec2(1, 1), 0).r);
#endif
}

float cell_z(vec4 z, vec2 f) {
  return f.x >= f.y ? z.x + f.x * (z.y - z.x) + f.y * (z.w - z.y) : z.x + f.y * (z.z - z.x) + f.x * (z.w - z.z);
}

bool refine(float footprint, vec3 coarse_n, out vec3 hit) {
  vec3 d = normalize(v_world_pos - u_eye);
  if (coarse_n.z < 0.0) coarse_n = -coarse_n;
  // How fast the ray sinks below the coarse triangle (vertical gap per unit
  // of t): the band is crossed between -half_span and +half_span.
  float rate = -dot(d, coarse_n) / max(coarse_n.z, 1e-6);
  if (rate <= 0.0) return false;  // seen from below or edge-on: keep the coarse point
  float half_span = v_search_error / rate;
  // Where the band spans less than a pixel across the map the coarse point is
  // as good (measured: marching those too changed no pixel of the tests).
  float travel = 2.0 * half_span * length(d.xy) / (min(u_cell.x, u_cell.y) * footprint);
  if (travel < 1.0) return false;
  // The ray in sample space: S(t) = s0 + t·D (col, row, ẑ).
  vec3 s0 = vec3(to_sample(v_world_pos), (v_world_pos.z - u_z_offset) / u_alpha_z_dz);
  vec3 D = vec3(d.x / u_cell.x, -d.y / u_cell.y, d.z / u_alpha_z_dz);
  ivec2 cells = u_size - 1;
  // The band, clipped to the map.
  float ta = -half_span, tb = half_span;
  for (int k = 0; k < 2; ++k) {
    if (abs(D[k]) < 1e-12) continue;
    float t0 = (0.0 - s0[k]) / D[k], t1 = (float(cells[k]) - s0[k]) / D[k];
    ta = max(ta, min(t0, t1));
    tb = min(tb, max(t0, t1));
  }
  if (ta >= tb) return false;
  vec3 p = s0 + ta * D;
  ivec2 c = clamp(ivec2(floor(p.xy)), ivec2(0), cells - 1);
  int level = clamp(int(log2(footprint)), 0, u_max_top_level);
  float t = ta;
  // 1/D, and +inf where the ray runs along an axis (never leaves across it).
  vec2 inv = vec2(abs(D.x) > 1e-12 ? 1.0 / D.x : 0.0, abs(D.y) > 1e-12 ? 1.0 / D.y : 0.0);
  bvec2 moves = bvec2(abs(D.x) > 1e-12, abs(D.y) > 1e-12);
  bool first = true;
  for (int i = 0; i < u_march_nodes; ++i) {
    // The node of `level` holding cell c (u_max_heights' level k is node
    // level k + 1; the last node of a row or column reaches the edge).
    ivec2 last = level == 0 ? cells - 1 : textureSize(u_max_heights, level - 1) - 1;
    ivec2 node = min(c >> level, last);
    ivec2 lo = node << level;
    ivec2 hi = ivec2(node.x == last.x ? cells.x : (node.x + 1) << level, node.y == last.y ? cells.y : (node.y + 1) << level);
    // Where the ray leaves the node's column.
    vec2 exits = (vec2(D.x > 0.0 ? hi.x : lo.x, D.y > 0.0 ? hi.y : lo.y) - s0.xy) * inv;
    exits = vec2(moves.x ? exits.x : 1e30, moves.y ? exits.y : 1e30);
    float t_exit = min(min(exits.x, exits.y), tb);
    float z_in = s0.z + t * D.z, z_out = s0.z + t_exit * D.z;
    vec4 z = level == 0 ? corners(c) : vec4(texelFetch(u_max_heights, node, level - 1).r);
    bool above = min(z_in, z_out) > max(max(z.x, z.y), max(z.z, z.w));
    if (!above && level > 0) {  // it may cross in there: look closer
      --level;
      continue;
    }
    if (!above) {
      // Level 0: the cell's two triangles, in the order the ray meets them.
      vec2 base = vec2(c);
      float g_in = z_in - cell_z(z, s0.xy + t * D.xy - base);
      if (g_in <= 0.0) {
        if (first) return false;  // the band started below the mesh: keep the coarse point
        hit = vec3(s0.xy + t * D.xy, z_in);
        return true;
      }
      // The diagonal fx = fy cuts the segment at most once; cell_z picks the
      // triangle by the point (at the diagonal both agree).
      float e_in = (s0.x + t * D.x - base.x) - (s0.y + t * D.y - base.y);
      float de = D.x - D.y;
      float t_mid = abs(de) > 1e-12 ? t - e_in / de : t_exit;
      float tm = (t_mid > t && t_mid < t_exit) ? t_mid : t_exit;
      float g_mid = (s0.z + tm * D.z) - cell_z(z, s0.xy + tm * D.xy - base);
      float ua = t, ub = tm, ga = g_in, gb = g_mid;
      if (g_mid > 0.0 && tm < t_exit) {
        ua = tm;
        ga = g_mid;
        ub = t_exit;
        gb = z_out - cell_z(z, s0.xy + t_exit * D.xy - base);
      }
      if (gb <= 0.0) {
        hit = s0 + (ua + (ub - ua) * ga / (ga - gb)) * D;
        return true;
      }
    }
    first = false;
    if (t_exit >= tb) return false;
    // On to the next node along the ray.
    t = t_exit;
    if (exits.x <= exits.y) {
      c.x = D.x > 0.0 ? hi.x : lo.x - 1;
      c.y = clamp(int(floor(s0.y + t * D.y)), lo.y, hi.y - 1);
    } else {
      c.y = D.y > 0.0 ? hi.y : lo.y - 1;
      c.x = clamp(int(floor(s0.x + t * D.x)), lo.x, hi.x - 1);
    }
    if (any(lessThan(c, ivec2(0))) || any(greaterThanEqual(c, cells))) return false;
    // Coarser again only where the ray left the parent node too.
    if (level < u_max_top_level && (c >> (level + 1)) != (node >> 1)) ++level;
  }
  return false;
}

void main() {
  vec2 sample_at = v_sample;
  // Samples per pixel here, and the triangle's normal (derivatives taken
  // before any branch).
  float footprint = max(max(length(dFdx(v_sample)), length(dFdy(v_sample))), 1.0);
  vec3 coarse_n = cross(dFdx(v_world_pos), dFdy(v_world_pos));
  vec3 hit;
  // Only a patch whose cells span more than a pixel is marched: on one drawn
  // below a pixel per cell (a map finer than the screen) the coarse point is
  // within a pixel of the full mesh's, and its own height is what the pixel
  // can show (render/terrain.hpp).
  bool magnified = v_stride > footprint;
  bool refined = v_search_error > 0.0 && v_side < 0 && magnified && refine(footprint, coarse_n, hit);
  if (refined) sample_at = hit.xy;
  vec2 uv = (sample_at + 0.5) / vec2(u_size);
  vec3 n_world;
  float h;
  float shade = 1.0;
  if (v_side < 0) {
    // Rows grow down the image while graphics y grows up.
    // Mip level from the unrefined sample coordinates' footprint: the
    // refined ones jump between neighbouring pixels (a march that lands
    // across a flank), and their derivatives would pick a far too coarse
    // level there.
    float lod = log2(footprint);
    vec2 g = textureLod(u_gradients, uv, lod).rg;
    n_world = normalize(vec3(-g.x * u_alpha_z_dz / u_cell.x, g.y * u_alpha_z_dz / u_cell.y, 1.0));
    // Colour at the height of the drawn point: where the ray march found
    // the full mesh, its height; on a coarse patch whose cells span pixels,
    // the map's height there (the band is under a pixel wide: the patch may
    // be far off in colour, a low relief stretched over the colour map,
    // while near in shape); else the triangle's own (exact on a patch of
    // stride 1; on one drawn below a pixel per cell the height the pixel can
    // show, where the texture's bilinear height would stripe a staircased
    // wall spanned by the triangle).
    h = refined ? hit.z : magnified && v_search_error > 0.0 ? textureLod(u_heights, uv, lod).r : v_height;
  } else {
    n_world = v_side == 0 ? vec3(-1, 0, 0) : v_side == 1 ? vec3(1, 0, 0) : v_side == 2 ? vec3(0, 1, 0) : vec3(0, -1, 0);
    h = v_height;
    shade = 0.55;
  }
  vec3 n = normalize(mat3(u_view) * n_world);
  vec3 v = normalize(-v_view_pos);
  if (v_side < 0 && !gl_FrontFacing) n = -n;     // the underside, seen from below
  if (v_side >= 0 && dot(n, v) < 0.0) n = -n;    // a wall seen from inside
  vec3 l = normalize(u_light_view);
  vec3 albedo = to_linear(texture(u_colormap, vec2((h * 255.0 + 0.5) / 256.0, 0.5)).rgb);
  float diffuse = max(dot(n, l), 0.0);
  float sky = 0.5 + 0.5 * n_world.z;  // a little light from above
  float spec = pow(max(dot(n, normalize(l + v)), 0.0), 48.0);
  vec3 lit = albedo * (0.10 + 0.12 * sky + 0.85 * diffuse) * shade + vec3(0.18 * spec * shade);
  frag_color = vec4(to_srgb(lit), 1.0);
}
