#version 300 es
precision highp float;
in vec3 v_worldPosition;
in vec3 v_worldNormal;
uniform vec3 u_lightWorldPosition;
uniform vec3 u_viewWorldPosition;
uniform vec4 u_color;
uniform float u_shininess;
uniform float u_specularStrength;
uniform vec3 u_lightColor;
out vec4 outColor;
void main() {
  vec3 N = normalize(v_worldNormal);
  vec3 L = normalize(u_lightWorldPosition - v_worldPosition);
  vec3 V = normalize(u_viewWorldPosition - v_worldPosition);
  vec3 H = normalize(L + V);
  float NdotL = dot(N, L);
  vec3 diffuse = u_lightColor * u_color.rgb * max(NdotL, 0.0);
  vec3 specular = vec3(0.0);
  if (NdotL > 0.0) {
    specular = u_lightColor * u_color.rgb * u_specularStrength * pow(max(dot(N, H), 0.0), u_shininess);
  }
  outColor = vec4(diffuse + specular, 1.0);
}
