#version 330 core

// Phong lighting with a directional light: fragment shader.
//
//     colour = A + D + S
//     A = k_a * i_a
//     D = k_d * i_d * max(n . l, 0)
//     S = k_s * i_s * max(r . v, 0)^m_shi    where n . l > 0, else 0
//
// All vectors are unit length and in view space:
//     n  the surface normal
//     l  from the surface toward the light
//     v  from the surface toward the camera (the camera sits at the origin)
//     r  l mirrored about n: the direction a perfect mirror would send the light
// Products of colours are taken per channel.

in vec3 vPosition; // interpolated view-space position
in vec3 vNormal;   // interpolated view-space normal

uniform vec3 uKa;         // material ambient reflectance k_a
uniform vec3 uKd;         // material diffuse reflectance k_d
uniform vec3 uKs;         // material specular reflectance k_s
uniform float uShininess; // Phong exponent m_shi: the larger, the smaller the highlight

uniform vec3 uLightAmbient;   // light ambient intensity i_a
uniform vec3 uLightDiffuse;   // light diffuse intensity i_d
uniform vec3 uLightSpecular;  // light specular intensity i_s
uniform vec3 uLightDirection; // unit vector along which the light travels (view space)

out vec4 fragColor;

void main() {
    // Interpolating unit vectors across a triangle gives vectors shorter than 1:
    // normalize again for every fragment.
    vec3 n = normalize(vNormal);
    // MISTAKE (diffuse.two_sided_flip): see mistake.toml
    if (!gl_FrontFacing) n = -n;

    // uLightDirection points the way the light travels, from the light onto the
    // surface. Lighting needs the opposite: from the surface toward the light.
    vec3 l = normalize(-uLightDirection);

    // The camera is at the origin of view space, so the vector from the point p
    // toward it is 0 - p.
    vec3 v = normalize(-vPosition);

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
    fragColor = vec4(ambient + diffuse + specular, 1.0);
}
