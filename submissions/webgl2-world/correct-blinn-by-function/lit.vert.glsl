#version 300 es
// WebGL2 point light, lit per fragment in world space: vertex shader. It hands the fragment
// shader the world-space normal and the vectors from the surface to the light and to the eye,
// none of them normalized (the fragment shader normalizes after interpolation).
in vec4 a_position;
in vec3 a_normal;
uniform mat4 u_worldViewProjection;
uniform mat4 u_world;
uniform mat4 u_worldInverseTranspose;
out vec3 v_normal;
out vec3 v_surfaceToLight;
out vec3 v_surfaceToView;
uniform vec3 u_lightWorldPosition;
uniform vec3 u_viewWorldPosition;
void main() {
  gl_Position = u_worldViewProjection * a_position;
  // Normals turn with the inverse transpose, which keeps them perpendicular to the surface
  // under a non-uniform scale.
  v_normal = mat3(u_worldInverseTranspose) * a_normal;
  vec3 surfaceWorldPosition = (u_world * a_position).xyz;
  v_surfaceToLight = u_lightWorldPosition - surfaceWorldPosition;
  v_surfaceToView = u_viewWorldPosition - surfaceWorldPosition;
}
