#version 330 core

// Gouraud shading, point light - fragment shader

in vec3 vColour;

out vec4 fragColor;

void main() {
    fragColor = vec4(vColour, 1.0);
}
