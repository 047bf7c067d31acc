#version 300 es
in vec4 a_position;
in vec3 a_normal;
uniform mat4 u_worldViewProjection;
uniform mat4 u_world;
uniform mat4 u_worldInverseTranspose;
uniform vec3 u_lightWorldPosition;
uniform vec3 u_viewWorldPosition;
out vec3 v_normal;
out vec3 v_surfaceToLight;
out vec3 v_surfaceToView;
void main() {
  vec4 worldPosition = u_world * a_position;
  gl_Position = u_worldViewProjection * a_position;
  // w = 0: a direction, which the translation in the last column does not move.
  v_normal = (u_worldInverseTranspose * vec4(a_normal, 0.0)).xyz;
  v_surfaceToLight = u_lightWorldPosition - worldPosition.xyz;
  v_surfaceToView = u_viewWorldPosition - worldPosition.xyz;
}
