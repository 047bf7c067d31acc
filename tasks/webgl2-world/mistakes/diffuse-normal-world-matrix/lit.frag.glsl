#version 300 es
// WebGL2 point light, lit per fragment in world space: fragment shader.
//     colour = u_color.rgb * (max(n . l, 0) + u_specularStrength * max(n . h, 0)^u_shininess) * u_lightColor
// with the highlight only where n . l > 0, and h = normalize(l + v), the half vector.
precision mediump float;
in vec3 v_normal;
in vec3 v_surfaceToLight;
in vec3 v_surfaceToView;
uniform vec4 u_color;
uniform float u_shininess;
uniform float u_specularStrength;
uniform vec3 u_lightColor;
out vec4 outColor;
void main() {
  vec3 normal = normalize(v_normal);
  vec3 toLight = normalize(v_surfaceToLight);
  vec3 toView = normalize(v_surfaceToView);
  vec3 halfVector = normalize(toLight + toView);
  float light = max(dot(normal, toLight), 0.0);
  float specular = 0.0;
  if (light > 0.0) specular = u_specularStrength * pow(max(dot(normal, halfVector), 0.0), u_shininess);
  outColor = vec4(u_color.rgb * (light + specular) * u_lightColor, 1.0);
}
