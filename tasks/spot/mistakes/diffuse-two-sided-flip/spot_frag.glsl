#version 330 core

// Phong lighting with a spot light: fragment shader.
//
//     colour = A + f * (D + S)
//     A = k_a * i_a
//     D = k_d * i_d * max(n . l, 0)
//     S = k_s * i_s * max(r . v, 0)^m_shi    where n . l > 0, else 0
//
// A spot light is a point light that shines into a cone only. With d the cone's axis
// (the way the light points) and c = (-l) . d the cosine of the angle between the axis
// and the ray from the light to the point, the spot factor is
//     f = max(c, 0)^e    where c >= cos(cutoff): inside the cone
//     f = 0              outside it
// The exponent e concentrates the light toward the axis. The ambient term stands for
// light bounced around the whole scene, so the cone does not affect it.
//
// All vectors are unit length and in view space:
//     n  the surface normal
//     l  from the surface point p toward the light: normalize(light position - p)
//     v  from the surface toward the camera (the camera sits at the origin)
//     r  l mirrored about n: the direction a perfect mirror would send the light
// This task has no distance attenuation. Products of colours are taken per channel.

in vec3 vPosition; // interpolated view-space position
in vec3 vNormal;   // interpolated view-space normal

uniform vec3 uKa;         // material ambient reflectance k_a
uniform vec3 uKd;         // material diffuse reflectance k_d
uniform vec3 uKs;         // material specular reflectance k_s
uniform float uShininess; // Phong exponent m_shi: the larger, the smaller the highlight

uniform vec3 uLightAmbient;    // light ambient intensity i_a
uniform vec3 uLightDiffuse;    // light diffuse intensity i_d
uniform vec3 uLightSpecular;   // light specular intensity i_s
uniform vec3 uLightPosition;   // light position (view space, like vPosition)
uniform vec3 uLightDirection;  // the cone's axis: the way the spot light points (view space)
uniform float uSpotCosCutoff;  // cosine of the cone's half-angle (not the angle itself)
uniform float uSpotExponent;   // spot exponent e: the larger, the more the light gathers at the axis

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

    // The spot factor. -l runs from the light to the point, the same way as the axis d
    // when the point lies on the axis, so c is the cosine of the angle off the axis.
    // Comparing cosines: the smaller the angle, the LARGER its cosine, so a point is
    // inside the cone when c >= cos(cutoff).
    vec3 d = normalize(uLightDirection);
    float c = dot(-l, d);
    float spot = 0.0;
    if (c >= uSpotCosCutoff) {
        spot = pow(max(c, 0.0), uSpotExponent);
    }

    // Ambient: the same everywhere, inside the cone and out.
    vec3 ambient = uKa * uLightAmbient;

    // Diffuse (Lambert), dimmed by the spot factor. A surface facing away from the
    // light receives no light, not negative light.
    float nDotL = dot(n, l);
    vec3 diffuse = spot * uKd * uLightDiffuse * max(nDotL, 0.0);

    // Specular, dimmed by the spot factor, and only on a surface that faces the light.
    vec3 specular = vec3(0.0);
    if (nDotL > 0.0) {
        // reflect(I, N) mirrors the incident direction I about N; the light arrives
        // along -l. This equals 2 (n . l) n - l.
        vec3 r = reflect(-l, n);

        // Clamp before pow: pow of a negative number is undefined (NaN in practice).
        float rDotV = max(dot(r, v), 0.0);
        specular = spot * uKs * uLightSpecular * pow(rDotV, uShininess);
    }

    // The raw sum; the display clamps it to [0, 1].
    fragColor = vec4(ambient + diffuse + specular, 1.0);
}
