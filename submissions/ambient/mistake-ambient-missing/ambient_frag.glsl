#version 330 core

// Ambient shading - fragment shader

uniform vec3 uKa;
uniform vec3 uLightAmbient;

out vec4 fragColor;

void main() {
    fragColor = vec4(0.0, 0.0, 0.0, 1.0);
}
