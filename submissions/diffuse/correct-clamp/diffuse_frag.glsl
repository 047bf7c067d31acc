#version 330 core

// Diffuse shading, directional light - fragment shader

in vec3 vNormal;

uniform vec3 uKa;
uniform vec3 uKd;

uniform vec3 uLightAmbient;
uniform vec3 uLightDiffuse;
uniform vec3 uLightDirection;

out vec4 fragColor;

void main() {
    vec3 n = normalize(vNormal);
    vec3 l = normalize(-uLightDirection);

    vec3 ambient = uKa * uLightAmbient;

    float nDotL = clamp(dot(n, l), 0.0, 1.0);
    vec3 diffuse = uKd * uLightDiffuse * nDotL;

    fragColor = vec4(clamp(ambient + diffuse, 0.0, 1.0), 1.0);
}
