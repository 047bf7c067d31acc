#version 330 core

// The headlight shader (the course framework's default shader): fragment shader.
//
//     colour = mix(k_d / 4, k_d, |n . v|)
//
// As if a lamp sat on the camera: a surface that faces the camera shows its full
// diffuse colour k_d, a surface seen edge-on a quarter of it. There are no light
// uniforms: the light is wherever the camera is. Both vectors are unit length and in
// view space:
//     n  the surface normal
//     v  from the surface toward the camera (the camera sits at the origin)

in vec3 vPosition; // interpolated view-space position
in vec3 vNormal;   // interpolated view-space normal

uniform vec3 uKd; // material diffuse reflectance k_d: the object's colour

out vec4 fragColor;

void main() {
    // Interpolating unit vectors across a triangle gives vectors shorter than 1:
    // normalize again for every fragment.
    // MISTAKE (diffuse.normal_not_renormalized): see mistake.toml
    vec3 n = vNormal;

    // The camera is at the origin of view space, so the vector from the point p
    // toward it is 0 - p.
    vec3 v = normalize(-vPosition);

    // How directly the surface faces the camera: 1 head-on, 0 edge-on. The absolute
    // value lights the back of an open surface (seen from behind, n . v < 0) just like
    // its front; it also keeps the weight of mix inside [0, 1].
    float facing = abs(dot(n, v));

    // mix(a, b, t) = a + (b - a) * t: k_d / 4 when t = 0, k_d when t = 1.
    vec3 colour = mix(uKd / 4.0, uKd, facing);

    fragColor = vec4(colour, 1.0);
}
