#version 330 core
// Headlight shading like the surface (terrain.frag), with a per-object
// colour, shininess and opacity.
uniform vec4 u_color;        // sRGB + alpha
uniform float u_shininess;
uniform float u_specular;
uniform vec3 u_light_view;
in vec3 v_view_pos;
in vec3 v_normal;
out vec4 frag_color;
void main() {
  vec3 n = normalize(v_normal);
  vec3 v = normalize(-v_view_pos);
  if (dot(n, v) < 0.0) n = -n;
  vec3 l = normalize(u_light_view);
  vec3 albedo = pow(u_color.rgb, vec3(2.2));
  float diffuse = max(dot(n, l), 0.0);
  float rim = pow(1.0 - max(dot(n, v), 0.0), 3.0);
  float spec = pow(max(dot(n, normalize(l + v)), 0.0), u_shininess);
  vec3 lit = albedo * (0.18 + 0.82 * diffuse) + vec3(u_specular * spec) + 0.12 * rim * albedo;
  frag_color = vec4(pow(clamp(lit, 0.0, 1.0), vec3(1.0 / 2.2)), u_color.a);
}
