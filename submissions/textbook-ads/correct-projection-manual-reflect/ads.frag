#version 410 core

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
    vec3 normal = normalize(Normal);
    vec3 toLight;
    if (Light.Position.w == 0.0)
        toLight = normalize(Light.Position.xyz);
    else
        toLight = normalize(Light.Position.xyz - Position);
    vec3 toEye = normalize(-Position);

    float lambert = dot(toLight, normal);
    vec3 colour = Light.La * Material.Ka;
    if (lambert > 0.0) {
        vec3 mirrored = 2.0 * lambert * normal - toLight;   // reflect(-toLight, normal), by hand
        float cosAlpha = clamp(dot(mirrored, toEye), 0.0, 1.0);
        colour += Light.L * (Material.Kd * lambert + Material.Ks * pow(cosAlpha, Material.Shininess));
    }
    FragColor = vec4(colour, 1.0);
}
