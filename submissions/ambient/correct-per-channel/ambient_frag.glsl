#version 330 core

// Ambient - fragment shader

in VertexData {
    vec3 position;
} fIn;

uniform vec3 uKa;
uniform vec3 uLightAmbient;

out vec4 fragColor;

void main() {
    float r = uKa.r * uLightAmbient.r;
    float g = uKa.g * uLightAmbient.g;
    float b = uKa.b * uLightAmbient.b;
    fragColor = vec4(r, g, b, 1.0);
}
