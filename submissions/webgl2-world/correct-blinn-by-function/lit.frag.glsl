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

// Blinn-Phong for one light; returns (diffuse factor, specular factor).
vec2 blinnPhong(vec3 n, vec3 l, vec3 v) {
  float lambert = max(dot(n, l), 0.0);
  if (lambert == 0.0) return vec2(0.0);
  vec3 h = (l + v) / length(l + v);
  return vec2(lambert, u_specularStrength * pow(clamp(dot(n, h), 0.0, 1.0), u_shininess));
}

void main() {
  vec2 f = blinnPhong(normalize(v_normal), normalize(v_surfaceToLight), normalize(v_surfaceToView));
  vec3 lit = (f.x + f.y) * u_lightColor;
  outColor = vec4(lit * u_color.rgb, u_color.a);
}
