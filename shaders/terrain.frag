#version 330 core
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
uniform ivec2 u_size;
uniform vec2 u_cell;
uniform float u_alpha_z_dz;  // α_z·Δz (Eq. 4.3): graphics z per unit of ẑ
uniform float u_z_offset;
uniform mat4 u_view;
uniform vec3 u_light_view;   // direction towards the light, view space
uniform vec3 u_eye;          // graphics coordinates
uniform int u_search_steps;

in vec2 v_sample;
in vec3 v_view_pos;
in vec3 v_world_pos;
in float v_height;
flat in int v_side;
flat in float v_search_error;  // largest vertical error of this patch's triangles (0: exact)

out vec4 frag_color;

// Cheap gamma 2 instead of the exact sRGB curve: the fragment shader is the
// fill-rate cost on llvmpipe.
vec3 to_linear(vec3 c) { return c * c; }
vec3 to_srgb(vec3 c) { return sqrt(clamp(c, 0.0, 1.0)); }

// Sample coordinates (col, row) of a graphics point.
vec2 to_sample(vec3 p) {
  return vec2(p.x / u_cell.x + 0.5 * float(u_size.x - 1), -p.y / u_cell.y + 0.5 * float(u_size.y - 1));
}
// Exact heights (level 0) for the ray march.
float surface_z(vec2 s) { return u_z_offset + u_alpha_z_dz * textureLod(u_heights, (s + 0.5) / vec2(u_size), 0.0).r; }

// A coarse patch's triangles lie within v_search_error of the true surface.
// March the eye ray through that band to where it crosses the full-resolution
// surface, so colour and normal are those the naive mesh would show here.
vec2 refine(vec2 s0) {
  vec3 d = normalize(v_world_pos - u_eye);
  vec2 g = textureLod(u_gradients, (s0 + 0.5) / vec2(u_size), 0.0).rg;
  vec3 n = vec3(-g.x * u_alpha_z_dz / u_cell.x, g.y * u_alpha_z_dz / u_cell.y, 1.0);
  float rate = -dot(d, n);  // how fast the ray sinks into the surface
  float half_span = v_search_error / max(rate, 0.25);
  // How far the ray moves across the map within the band, in samples: below
  // a quarter sample the coarse hit is as good; otherwise steps of at most
  // half a sample (up to u_search_steps).
  float travel = 2.0 * half_span * length(d.xy) / min(u_cell.x, u_cell.y);
  if (travel < 0.25) return s0;
  int steps = min(int(ceil(travel / 0.5)), u_search_steps);
  float t = -half_span;
  float step_t = 2.0 * half_span / float(steps);
  vec3 p = v_world_pos + t * d;
  float f_prev = p.z - surface_z(to_sample(p));
  if (f_prev <= 0.0) return s0;
  for (int i = 1; i <= steps; ++i) {
    float tn = -half_span + step_t * float(i);
    vec3 q = v_world_pos + tn * d;
    float f = q.z - surface_z(to_sample(q));
    if (f <= 0.0) {
      float tc = t + step_t * f_prev / (f_prev - f);  // secant between the bracketing steps
      return to_sample(v_world_pos + tc * d);
    }
    t = tn;
    f_prev = f;
  }
  return s0;
}

void main() {
  vec2 sample_at = v_sample;
  if (v_search_error > 0.0 && v_side < 0) sample_at = refine(v_sample);
  vec2 uv = (sample_at + 0.5) / vec2(u_size);
  vec3 n_world;
  float h;
  float shade = 1.0;
  if (v_side < 0) {
    // Rows grow down the image while graphics y grows up.
    vec2 g = texture(u_gradients, uv).rg;
    n_world = normalize(vec3(-g.x * u_alpha_z_dz / u_cell.x, g.y * u_alpha_z_dz / u_cell.y, 1.0));
    // Colour at the height of the drawn point: on a triangle that spans a
    // cliff the bilinear texture height differs from the triangle's own, and
    // the colour would stripe along a staircased wall. Only where the ray
    // march moved the point is the texture (the surface it marched) right.
    h = sample_at == v_sample ? v_height : texture(u_heights, uv).r;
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
