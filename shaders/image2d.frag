#version 330 core
// Mode 0: normalized heights ẑ through the colour map (texel-centre mapped,
// so gray shows round(255·ẑ) within half a level); a map with no height
// range at all (u_flat) shows the colour map's middle, not its bottom: no
// relief, and the marks drawn over it stay visible. Mode 1: an RGB frame.
uniform sampler2D u_image;
uniform sampler2D u_colormap;
uniform int u_mode;
uniform int u_flat;
in vec2 v_uv;
out vec4 frag_color;
void main() {
  if (u_mode == 0) {
    float h = u_flat != 0 ? 0.5 : texture(u_image, v_uv).r;
    frag_color = vec4(texture(u_colormap, vec2((h * 255.0 + 0.5) / 256.0, 0.5)).rgb, 1.0);
  } else {
    frag_color = vec4(texture(u_image, v_uv).rgb, 1.0);
  }
}
