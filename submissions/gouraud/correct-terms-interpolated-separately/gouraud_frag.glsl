#version 330 core

// Gouraud shading - fragment shader

in vec3 vAmbient;
in vec3 vDiffuse;
in vec3 vSpecular;

out vec4 fragColor;

void main() {
    fragColor = vec4(vAmbient + vDiffuse + vSpecular, 1.0);
}
