#version 330 core

// Phong lighting with emission and a point light: fragment shader.
//
//     colour = E + A + D + S
//     E = k_e
//     A = k_a * i_a
//     D = k_d * i_d * max(n . l, 0)
//     S = k_s * i_s * max(r . v, 0)^m_shi    where n . l > 0, else 0
//
// Emission is light the surface gives off itself, like a lamp's glass: it depends on
// no light and no direction, so it is the material's emission k_e alone.
//
// All vectors are unit length and in view space:
//     n  the surface normal
//     l  from the surface point p toward the light: normalize(light position - p)
//     v  from the surface toward the camera (the camera sits at the origin)
//     r  l mirrored about n: the direction a perfect mirror would send the light
// This task has no distance attenuation. Products of colours are taken per channel.

in vec3 vPosition; // interpolated view-space position
in vec3 vNormal;   // interpolated view-space normal

uniform vec3 uKe;         // material emission k_e
uniform vec3 uKa;         // material ambient reflectance k_a
uniform vec3 uKd;         // material diffuse reflectance k_d
uniform vec3 uKs;         // material specular reflectance k_s
uniform float uShininess; // Phong exponent m_shi: the larger, the smaller the highlight

uniform vec3 uLightAmbient;  // light ambient intensity i_a
uniform vec3 uLightDiffuse;  // light diffuse intensity i_d
uniform vec3 uLightSpecular; // light specular intensity i_s
uniform vec3 uLightPosition; // light position (view space, like vPosition)

out vec4 fragColor;

void main() {
    // Interpolating unit vectors across a triangle gives vectors shorter than 1:
    // normalize again for every fragment.
    vec3 n = normalize(vNormal);
    // MISTAKE (diffuse.two_sided_flip): see mistake.toml
    if (!gl_FrontFacing) n = -n;

    // From the point toward the light, per fragment.
    vec3 l = normalize(uLightPosition - vPosition);

    // The camera is at the origin of view space, so the vector from the point p
    // toward it is 0 - p.
    vec3 v = normalize(-vPosition);

    // Emission: the surface's own light, the same everywhere, lit or not.
    vec3 emission = uKe;

    // Ambient: the same everywhere.
    vec3 ambient = uKa * uLightAmbient;

    // Diffuse (Lambert): proportional to the cosine of the angle between n and l. A
    // surface facing away from the light receives no light, not negative light.
    float nDotL = dot(n, l);
    vec3 diffuse = uKd * uLightDiffuse * max(nDotL, 0.0);

    // Specular: bright where the mirror direction r points at the camera. Only a
    // surface that faces the light can reflect it; without this test a highlight
    // would also appear on the unlit side.
    vec3 specular = vec3(0.0);
    if (nDotL > 0.0) {
        // reflect(I, N) mirrors the incident direction I about N; the light arrives
        // along -l. This equals 2 (n . l) n - l.
        vec3 r = reflect(-l, n);

        // Clamp before pow: pow of a negative number is undefined (NaN in practice).
        float rDotV = max(dot(r, v), 0.0);
        specular = uKs * uLightSpecular * pow(rDotV, uShininess);
    }

    // The raw sum; the display clamps it to [0, 1].
    fragColor = vec4(emission + ambient + diffuse + specular, 1.0);
}
