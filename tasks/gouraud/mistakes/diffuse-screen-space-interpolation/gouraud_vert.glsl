#version 330 core

// Gouraud shading (Phong lighting per vertex) with a point light: vertex shader.
//
// Gouraud shading evaluates the lighting once per VERTEX, here, and lets the rasterizer
// interpolate the resulting colour across each triangle. It is cheaper than lighting
// every fragment, but a highlight that falls inside a triangle is missed or smeared,
// and on a coarse mesh the triangles show. The lighting is the Phong model:
//
//     colour = A + D + S
//     A = k_a * i_a
//     D = k_d * i_d * max(n . l, 0)
//     S = k_s * i_s * max(r . v, 0)^m_shi    where n . l > 0, else 0
//
// All vectors are unit length and in view space (the camera sits at the origin and
// looks down -Z), taken at the vertex:
//     n  the vertex normal
//     l  from the vertex toward the light: normalize(light position - p)
//     v  from the vertex toward the camera
//     r  l mirrored about n: the direction a perfect mirror would send the light
// This task has no distance attenuation. Products of colours are taken per channel.

layout(location = 0) in vec3 aPosition; // object-space position
layout(location = 1) in vec3 aNormal;   // object-space unit normal

uniform mat4 uProjectionMatrix; // view space -> clip space
uniform mat4 uModelViewMatrix;  // object space -> view space
uniform mat3 uNormalMatrix;     // inverse transpose of the upper-left 3x3 of uModelViewMatrix

uniform vec3 uKa;         // material ambient reflectance k_a
uniform vec3 uKd;         // material diffuse reflectance k_d
uniform vec3 uKs;         // material specular reflectance k_s
uniform float uShininess; // Phong exponent m_shi: the larger, the smaller the highlight

uniform vec3 uLightAmbient;  // light ambient intensity i_a
uniform vec3 uLightDiffuse;  // light diffuse intensity i_d
uniform vec3 uLightSpecular; // light specular intensity i_s
uniform vec3 uLightPosition; // light position (view space)

out vec3 vColour; // the lit colour of this vertex, interpolated across the triangle

void main() {
    vec4 viewPosition = uModelViewMatrix * vec4(aPosition, 1.0);
    vec3 p = viewPosition.xyz;

    // Normals are not transformed like positions: under a non-uniform scale the
    // model-view matrix would tilt them off the surface. The normal matrix keeps them
    // perpendicular to it, but may change their length: normalize.
    vec3 n = normalize(uNormalMatrix * aNormal);

    // From the vertex toward the light, and toward the camera at the origin.
    vec3 l = normalize(uLightPosition - p);
    vec3 v = normalize(-p);

    // Ambient: the same everywhere.
    vec3 ambient = uKa * uLightAmbient;

    // Diffuse (Lambert): proportional to the cosine of the angle between n and l. A
    // surface facing away from the light receives no light, not negative light.
    float nDotL = dot(n, l);
    vec3 diffuse = uKd * uLightDiffuse * max(nDotL, 0.0);

    // Specular: bright where the mirror direction r points at the camera, and only
    // where the surface faces the light.
    vec3 specular = vec3(0.0);
    if (nDotL > 0.0) {
        // reflect(I, N) mirrors the incident direction I about N; the light arrives
        // along -l. This equals 2 (n . l) n - l.
        vec3 r = reflect(-l, n);

        // Clamp before pow: pow of a negative number is undefined (NaN in practice).
        float rDotV = max(dot(r, v), 0.0);
        specular = uKs * uLightSpecular * pow(rDotV, uShininess);
    }

    // The raw sum, not clamped: the display clamps the interpolated colour.
    vColour = ambient + diffuse + specular;

    gl_Position = uProjectionMatrix * viewPosition;
    // MISTAKE (diffuse.screen_space_interpolation): see mistake.toml
    gl_Position /= gl_Position.w;
}
