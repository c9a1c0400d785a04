#version 330 core
// Lit objects in the 3-D view: tip ball, particles, tip and cantilever meshes.
uniform mat4 u_model;
uniform mat4 u_view;
uniform mat4 u_projection;
uniform mat3 u_normal_matrix;  // inverse transpose of the model-view's 3x3
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
out vec3 v_view_pos;
out vec3 v_normal;
void main() {
  vec4 p = u_view * u_model * vec4(a_position, 1.0);
  v_view_pos = p.xyz;
  v_normal = u_normal_matrix * a_normal;
  gl_Position = u_projection * p;
}
