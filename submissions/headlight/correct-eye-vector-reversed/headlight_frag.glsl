#version 330 core

// Default shader - fragment shader

in vec3 fPosition;
in vec3 fNormal;

uniform vec3 uKd;

out vec4 color;

void main() {
    vec3 toPoint = normalize(fPosition);
    float light = abs(dot(normalize(fNormal), toPoint));
    color = vec4(mix(uKd / 4, uKd, light), 1);
}
