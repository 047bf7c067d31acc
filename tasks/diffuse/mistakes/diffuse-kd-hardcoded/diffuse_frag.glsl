#version 330 core

// Diffuse lighting with a directional light: fragment shader.
//
//     colour = A + D
//     A = k_a * i_a
//     D = k_d * i_d * max(n . l, 0)
//
// n is the unit surface normal and l the unit vector from the surface toward the light,
// both in view space. Products of colours are taken per channel.

in vec3 vNormal; // interpolated view-space normal

uniform vec3 uKa; // material ambient reflectance k_a
uniform vec3 uKd; // material diffuse reflectance k_d

uniform vec3 uLightAmbient;   // light ambient intensity i_a
uniform vec3 uLightDiffuse;   // light diffuse intensity i_d
uniform vec3 uLightDirection; // unit vector along which the light travels (view space)

out vec4 fragColor;

void main() {
    // Interpolating unit vectors across a triangle gives vectors shorter than 1:
    // normalize again for every fragment.
    vec3 n = normalize(vNormal);

    // uLightDirection points the way the light travels, from the light onto the
    // surface. Lighting needs the opposite: from the surface toward the light.
    vec3 l = normalize(-uLightDirection);

    // Ambient: the same everywhere.
    vec3 ambient = uKa * uLightAmbient;

    // Diffuse (Lambert): proportional to the cosine of the angle between n and l. A
    // surface facing away from the light (n . l < 0) receives no light at all, not
    // negative light, hence the max.
    float nDotL = max(dot(n, l), 0.0);
    // MISTAKE (diffuse.kd_hardcoded): see mistake.toml
    vec3 diffuse = vec3(0.8) * uLightDiffuse * nDotL;

    // The raw sum; the display clamps it to [0, 1].
    fragColor = vec4(ambient + diffuse, 1.0);
}
