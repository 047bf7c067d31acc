#version 330 core

// Ambient - fragment shader

in vec3 fragPosition;
in vec3 fragNormal;

uniform vec3 uKa;
uniform vec3 uLightAmbient;

layout(location = 0) out vec4 color;

void main() {
    color = vec4(0.0, 0.0, 0.0, 1.0);
    color.rgb += uKa * uLightAmbient;
}
