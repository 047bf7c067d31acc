#version 330 core

// Blinn-Phong lighting with a point light: fragment shader.
//
//     colour = A + D + S
//     A = k_a * i_a
//     D = k_d * i_d * max(n . l, 0)
//     S = k_s * i_s * max(n . h, 0)^m_shi    where n . l > 0, else 0
//
// All vectors are unit length and in view space:
//     n  the surface normal
//     l  from the surface point p toward the light: normalize(light position - p)
//     v  from the surface toward the camera (the camera sits at the origin)
//     h  the half vector, halfway between l and v: normalize(l + v)
// Blinn's specular term compares the normal with the half vector instead of comparing
// the mirror direction with v: n . h is 1 exactly where a mirror would send the light
// into the camera, like r . v, but it falls off more slowly, so for the same exponent
// the highlight is wider than Phong's. This task has no distance attenuation.
// Products of colours are taken per channel.

in vec3 vPosition; // interpolated view-space position
in vec3 vNormal;   // interpolated view-space normal

uniform vec3 uKa;         // material ambient reflectance k_a
uniform vec3 uKd;         // material diffuse reflectance k_d
uniform vec3 uKs;         // material specular reflectance k_s
uniform float uShininess; // exponent m_shi: the larger, the smaller the highlight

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

    // Ambient: the same everywhere.
    vec3 ambient = uKa * uLightAmbient;

    // Diffuse (Lambert): proportional to the cosine of the angle between n and l. A
    // surface facing away from the light receives no light, not negative light.
    float nDotL = dot(n, l);
    vec3 diffuse = uKd * uLightDiffuse * max(nDotL, 0.0);

    // Specular: only a surface that faces the light can reflect it. Without this test
    // a highlight would also appear on the unlit side, since n . h can be positive
    // there.
    vec3 specular = vec3(0.0);
    if (nDotL > 0.0) {
        // l + v is twice as long as needed, or shorter, depending on the angle between
        // l and v: normalize it, or the cosine n . h is wrong.
        vec3 h = normalize(l + v);

        // Clamp before pow: pow of a negative number is undefined (NaN in practice).
        float nDotH = max(dot(n, h), 0.0);
        specular = uKs * uLightSpecular * pow(nDotH, uShininess);
    }

    // The raw sum; the display clamps it to [0, 1].
    fragColor = vec4(ambient + diffuse + specular, 1.0);
}
