#version 330 core

// Gouraud shading - fragment shader
// MISTAKE (diffuse.per_vertex): see mistake.toml

VERTEX_COLOUR in vec3 vColour;

out vec4 fragColor;

void main() {
    fragColor = vec4(vColour, 1.0);
}
