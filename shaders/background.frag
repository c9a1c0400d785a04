#version 330 core
// Vertical gradient with a soft vignette: light slate at the top, near black
// at the bottom, so the lit surface stands out.
uniform vec3 u_top;
uniform vec3 u_bottom;
in vec2 v_uv;
out vec4 frag_color;
void main() {
  vec3 c = mix(u_bottom, u_top, smoothstep(0.0, 1.0, v_uv.y));
  vec2 d = v_uv - vec2(0.5, 0.55);
  c *= 1.0 - 0.35 * dot(d, d);
  frag_color = vec4(c, 1.0);
}
