#version 330 core
// 2-D overlay in target pixels (x right, y down) -> clip space.
uniform vec2 u_target;
layout(location = 0) in vec2 a_pos;
layout(location = 1) in vec2 a_uv;
layout(location = 2) in vec4 a_color;
layout(location = 3) in float a_textured;
out vec2 v_uv;
out vec4 v_color;
out float v_textured;
void main() {
  v_uv = a_uv;
  v_color = a_color;
  v_textured = a_textured;
  gl_Position = vec4(a_pos.x / u_target.x * 2.0 - 1.0, 1.0 - a_pos.y / u_target.y * 2.0, 0.0, 1.0);
}
