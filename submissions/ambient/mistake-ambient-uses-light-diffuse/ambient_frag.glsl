#version 330 core

// Ambient shading - fragment shader

uniform vec3 uKa;
uniform vec3 uLightDiffuse;

out vec4 fragColor;

void main() {
    vec3 ambient = uKa * uLightDiffuse;
    fragColor = vec4(ambient, 1.0);
}
