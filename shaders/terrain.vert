#version 330 core
// The height map surface (render/terrain.cpp): vertices displaced from the
// normalized height texture ẑ (Eq. 4.1), laid out with the scaling of
// Eq. 4.2-4.3 (u_cell = α_xy·Δx, α_xy·Δy; graphics z = u_z_offset + u_alpha_z_dz·ẑ
// with u_alpha_z_dz = α_z·Δz, which is z_range for a map alone).
// Mode 0: a chunk's grid from gl_VertexID, heights fetched from the texture.
// Mode 1: the side walls. Mode 2: the naive mesh, vertices from a buffer.

uniform mat4 u_view_projection;
uniform mat4 u_view;
uniform sampler2D u_heights;
uniform ivec2 u_size;            // samples (xres, yres)
uniform vec2 u_cell;             // graphics size of one sample step
uniform float u_alpha_z_dz;      // α_z·Δz (Eq. 4.3): graphics z per unit of ẑ
uniform float u_z_offset;
uniform float u_base_z;          // bottom of the walls
uniform int u_mode;

layout(location = 0) in vec4 a_vertex;   // mode 1: col, row, bottom (0|1), side; mode 2: col, row, ẑ, 0
// Mode 0, per patch instance (render/terrain.cpp):
layout(location = 1) in ivec4 a_node;       // first sample col, row; stride; unused
layout(location = 2) in ivec4 a_neighbors;  // coarser neighbour's stride: left, right, top, bottom (0: none)
layout(location = 3) in float a_search_error;

const int kRowVerts = 5;  // the 4x4-cell patch

out vec2 v_sample;      // continuous sample coordinates for the fragment look-ups
out vec3 v_view_pos;
out vec3 v_world_pos;
out float v_height;     // normalized height of this point (walls: along the wall)
flat out int v_side;    // -1 surface, 0..3 wall side
flat out float v_search_error;
flat out float v_stride;  // samples per cell of this patch (0: walls, naive mesh)

float H(ivec2 s) { return texelFetch(u_heights, clamp(s, ivec2(0), u_size - 1), 0).r; }

// Height on a coarser neighbour's edge: linear between its two vertices,
// which sit at multiples of its stride (quadtree alignment).
float on_edge(ivec2 s, int axis, int stride) {
  int a = (s[axis] / stride) * stride;
  int b = min(a + stride, u_size[axis] - 1);
  ivec2 sa = s, sb = s;
  sa[axis] = a;
  sb[axis] = b;
  if (b <= a) return H(sa);
  return mix(H(sa), H(sb), float(s[axis] - a) / float(b - a));
}

void main() {
  vec2 s;
  float h;
  v_search_error = 0.0;
  v_stride = 0.0;
  if (u_mode == 0) {
    ivec2 local = ivec2(gl_VertexID % kRowVerts, gl_VertexID / kRowVerts);
    ivec2 si = min(a_node.xy + local * a_node.z, u_size - 1);
    h = H(si);
    const int last = kRowVerts - 1;
    if (local.x == 0 && a_neighbors.x > 0) h = on_edge(si, 1, a_neighbors.x);
    if (local.x == last && a_neighbors.y > 0) h = on_edge(si, 1, a_neighbors.y);
    if (local.y == 0 && a_neighbors.z > 0) h = on_edge(si, 0, a_neighbors.z);
    if (local.y == last && a_neighbors.w > 0) h = on_edge(si, 0, a_neighbors.w);
    s = vec2(si);
    v_side = -1;
    v_height = h;
    v_search_error = a_search_error;
    v_stride = float(a_node.z);
  } else if (u_mode == 1) {
    s = a_vertex.xy;
    float top = H(ivec2(a_vertex.xy));
    bool bottom = a_vertex.z > 0.5;
    h = top;
    v_side = int(a_vertex.w + 0.5);
    v_height = bottom ? 0.0 : top;
  } else {
    s = a_vertex.xy;
    h = a_vertex.z;
    v_side = -1;
    v_height = h;
  }
  float z = (u_mode == 1 && a_vertex.z > 0.5) ? u_base_z : u_z_offset + h * u_alpha_z_dz;
  vec3 p = vec3((s.x - 0.5 * float(u_size.x - 1)) * u_cell.x, -(s.y - 0.5 * float(u_size.y - 1)) * u_cell.y, z);
  v_sample = s;
  v_view_pos = (u_view * vec4(p, 1.0)).xyz;
  v_world_pos = p;
  gl_Position = u_view_projection * vec4(p, 1.0);
}
