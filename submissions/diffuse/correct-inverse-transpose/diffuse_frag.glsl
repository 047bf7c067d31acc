#version 330 core

// Fragment shader for the diffuse assignment.

in vec3 viewPos;
in vec3 viewNormal;

uniform vec3 uKa, uKd;
uniform vec3 uLightAmbient, uLightDiffuse;
uniform vec3 uLightDirection;

out vec4 finalColor;

void main() {
    vec3 N = normalize(viewNormal);
    vec3 L = -normalize(uLightDirection);
    float lambert = max(0.0, dot(L, N));
    finalColor = vec4(uKa * uLightAmbient + lambert * uLightDiffuse * uKd, 1.0);
}
