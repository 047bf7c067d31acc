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

vec3 phongModel(vec3 position, vec3 n) {
    vec3 s = Light.Position.w == 0.0 ? normalize(Light.Position.xyz) : normalize(Light.Position.xyz - position);
    vec3 v = normalize(-position);
    vec3 r = reflect(-s, n);
    vec3 ambient = Light.La * Material.Ka;
    vec3 diffuse = Light.L * Material.Kd * max(dot(s, n), 0.0);
    vec3 spec = Light.L * Material.Ks * pow(max(dot(r, v), 0.0), Material.Shininess);
    return ambient + diffuse + spec;
}

void main() {
    FragColor = vec4(phongModel(Position, normalize(Normal)), 1.0);
}
