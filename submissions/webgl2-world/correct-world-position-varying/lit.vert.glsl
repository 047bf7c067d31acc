#version 300 es
in vec4 a_position;
in vec3 a_normal;
uniform mat4 u_worldViewProjection;
uniform mat4 u_world;
uniform mat4 u_worldInverseTranspose;
out vec3 v_worldPosition;
out vec3 v_worldNormal;
void main() {
  gl_Position = u_worldViewProjection * a_position;
  v_worldPosition = (u_world * a_position).xyz;
  v_worldNormal = mat3(u_worldInverseTranspose) * a_normal;
}
