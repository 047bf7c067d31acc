#version 330 core

// Blinn-Phong - fragment shader

in vec3 vToLight;
in vec3 vToEye;
in vec3 vNormal;

uniform vec3 uKa;
uniform vec3 uKd;
uniform vec3 uKs;
uniform float uShininess;

uniform vec3 uLightAmbient;
uniform vec3 uLightDiffuse;
uniform vec3 uLightSpecular;

out vec4 fragColor;

void main() {
    vec3 N = normalize(vNormal);
    vec3 L = normalize(vToLight);
    vec3 V = normalize(vToEye);
    vec3 H = normalize(L + V);

    vec3 colour = uKa * uLightAmbient;
    float lambert = dot(N, L);
    if (lambert > 0.0) {
        colour += uKd * uLightDiffuse * lambert;
        colour += uKs * uLightSpecular * pow(max(dot(N, H), 0.0), uShininess);
    }
    fragColor = vec4(colour, 1.0);
}
