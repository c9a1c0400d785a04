#version 330 core
// Flat colour, or the font atlas' coverage as alpha for text.
uniform sampler2D u_atlas;
in vec2 v_uv;
in vec4 v_color;
in float v_textured;
out vec4 frag_color;
void main() {
  float coverage = v_textured > 0.5 ? texture(u_atlas, v_uv).r : 1.0;
  frag_color = vec4(v_color.rgb, v_color.a * coverage);
}
