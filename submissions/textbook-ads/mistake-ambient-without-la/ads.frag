#version 410

in vec3 Position;
in vec3 Normal;

uniform struct LightInfo {
    vec4 Position;
    vec3 La;
    vec3 L;
} Light;

uniform struct MaterialInfo {
    vec3 Ka;
    vec3 Kd;
    vec3 Ks;
    float Shininess;
} Material;

layout (location = 0) out vec4 FragColor;

void main() {
    vec3 n = normalize(Normal);
    vec3 s = Light.Position.w == 0.0 ? normalize(Light.Position.xyz) : normalize(Light.Position.xyz - Position);
    vec3 v = normalize(-Position);
    vec3 r = reflect(-s, n);
    float sDotN = max(dot(s, n), 0.0);
    vec3 spec = sDotN > 0.0 ? Material.Ks * pow(max(dot(r, v), 0.0), Material.Shininess) : vec3(0.0);
    FragColor = vec4(Material.Ka + Light.L * (Material.Kd * sDotN + spec), 1.0);
}
