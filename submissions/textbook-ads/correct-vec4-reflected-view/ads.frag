#version 410 core

in vec4 EyePosition;
in vec3 EyeNormal;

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
    vec3 n = normalize(EyeNormal);
    // In homogeneous coordinates: the light minus w times the point has w = 0 either way, and
    // is the vector toward the light (a point light, w = 1) or its direction (w = 0).
    vec4 toLight = Light.Position - Light.Position.w * EyePosition;
    vec3 s = normalize(toLight.xyz);
    vec3 v = normalize(-EyePosition.xyz);

    float sDotN = max(dot(s, n), 0.0);
    vec4 colour = vec4(Light.La * Material.Ka, 1.0);
    colour.rgb += Light.L * Material.Kd * sDotN;
    if (sDotN > 0.0) {
        // r . v = reflect(-s, n) . v = reflect(-v, n) . s: mirror the view vector instead.
        float rDotV = max(dot(reflect(-v, n), s), 0.0);
        colour.rgb += Light.L * Material.Ks * pow(rDotV, Material.Shininess);
    }
    FragColor = colour;
}
