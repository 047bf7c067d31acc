#version 300 es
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
  vec3 surfaceToLightDirection = normalize(v_surfaceToLight);
  vec3 surfaceToViewDirection = normalize(v_surfaceToView);
  vec3 halfVector = normalize(surfaceToLightDirection + surfaceToViewDirection);
  float light = dot(normal, surfaceToLightDirection);
  float specular = light > 0.0 ? pow(max(dot(normal, halfVector), 0.0), u_shininess) : 0.0;
  outColor = u_color * vec4(u_lightColor, 1.0);
  outColor.rgb *= max(light, 0.0) + u_specularStrength * specular;
}
