#version 410

in vec3 Position;
in vec3 Normal;

struct LightInfo {
    vec4 Position;
    vec3 La;
    vec3 L;
};
uniform LightInfo Light;

struct MaterialInfo {
    vec3 Ka;
    vec3 Kd;
    vec3 Ks;
    float Shininess;
};
uniform MaterialInfo Material;

layout (location = 0) out vec4 FragColor;

vec3 phongModel(vec3 position, vec3 n) {
    vec3 s;
    if (Light.Position.w == 0.0) s = normalize(vec3(Light.Position));
    else s = normalize(vec3(Light.Position) - position);
    vec3 v = normalize(-position);
    vec3 r = reflect(-s, n);
    float sDotN = dot(s, n);
    if (sDotN <= 0.0) return Light.La * Material.Ka;   // unlit: ambient only
    return Light.La * Material.Ka +
           Light.L * (Material.Kd * sDotN + Material.Ks * pow(max(dot(r, v), 0.0), Material.Shininess));
}

void main() {
    FragColor = vec4(phongModel(Position, normalize(Normal)), 1.0);
}
