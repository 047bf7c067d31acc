#version 330 core

// Gouraud shading: fragment shader.
//
// All the lighting happened in the vertex shader. The rasterizer has interpolated the
// three vertex colours of the triangle (a smooth blend, without the `flat` qualifier);
// the fragment shader only writes the result.

in vec3 vColour; // the vertex colours, interpolated

out vec4 fragColor;

void main() {
    fragColor = vec4(vColour, 1.0);
}
