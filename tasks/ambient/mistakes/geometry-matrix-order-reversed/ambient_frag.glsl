#version 330 core

// Ambient lighting: fragment shader.
//
// The ambient term stands in for light that has bounced around the scene so often that
// it arrives from every direction at once:
//
//     A = k_a * i_a
//
// k_a is the material's ambient reflectance and i_a the light's ambient intensity. Both
// are RGB colours and the product is taken per channel (red times red, ...).

uniform vec3 uKa;           // material ambient reflectance k_a
uniform vec3 uLightAmbient; // light ambient intensity i_a

// The colour written to the framebuffer (location 0).
out vec4 fragColor;

void main() {
    vec3 ambient = uKa * uLightAmbient;

    // An opaque surface: alpha is 1. The display clamps the colour to [0, 1].
    fragColor = vec4(ambient, 1.0);
}
