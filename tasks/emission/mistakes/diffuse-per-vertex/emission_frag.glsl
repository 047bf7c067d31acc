#version 330 core

// Phong shading with emission, point light, lit per vertex - fragment shader
// MISTAKE (diffuse.per_vertex): see mistake.toml

in vec3 vColour;

out vec4 fragColor;

void main() {
    fragColor = vec4(vColour, 1.0);
}
