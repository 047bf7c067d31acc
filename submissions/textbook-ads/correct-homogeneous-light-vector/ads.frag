#version 410

in VertexData {
    vec3 eyePos;
    vec3 eyeNormal;
} In;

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

// One formula for both kinds of light: xyz - w p is the light's position minus the point for
// w = 1, and the direction toward the light for w = 0.
vec3 towardLight(vec3 p) {
    return normalize(Light.Position.xyz - Light.Position.w * p);
}

vec3 ads(vec3 p, vec3 n) {
    vec3 s = towardLight(p);
    vec3 v = normalize(vec3(0.0) - p);
    vec3 r = reflect(-s, n);
    float lambert = max(dot(n, s), 0.0);
    float highlight = lambert > 0.0 ? pow(max(dot(v, r), 0.0), Material.Shininess) : 0.0;
    return Light.La * Material.Ka + Light.L * Material.Kd * lambert + Light.L * Material.Ks * highlight;
}

void main() {
    FragColor = vec4(ads(In.eyePos, normalize(In.eyeNormal)), 1.0);
}
