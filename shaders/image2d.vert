#version 330 core
// A textured rectangle in target pixels: the 2-D height image, the OM frame.
uniform vec2 u_target;
uniform vec4 u_rect;  // x0, y0, x1, y1 in pixels (y down)
out vec2 v_uv;
void main() {
  vec2 corner = vec2(float(gl_VertexID == 1 || gl_VertexID == 2 || gl_VertexID == 4),
                     float(gl_VertexID == 2 || gl_VertexID == 4 || gl_VertexID == 5));
  vec2 p = mix(u_rect.xy, u_rect.zw, corner);
  v_uv = corner;
  gl_Position = vec4(p.x / u_target.x * 2.0 - 1.0, 1.0 - p.y / u_target.y * 2.0, 0.0, 1.0);
}
