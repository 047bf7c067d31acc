#version 330 core

// Gouraud - fragment shader

in vec3 color;
out vec4 fragColor;

void main() {
    fragColor = vec4(color, 1.0);
}
