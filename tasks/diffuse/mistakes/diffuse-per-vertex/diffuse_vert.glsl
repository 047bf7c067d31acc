#version 330 core

// Diffuse lighting, directional light, lit per vertex - vertex shader
// MISTAKE (diffuse.per_vertex): see mistake.toml

layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;

uniform mat4 uProjectionMatrix;
uniform mat4 uModelViewMatrix;
uniform mat3 uNormalMatrix;
uniform vec3 uKa;
uniform vec3 uKd;
uniform vec3 uLightAmbient;
uniform vec3 uLightDiffuse;
uniform vec3 uLightDirection;

out vec3 vColour;

void main() {
    vec4 viewPosition = uModelViewMatrix * vec4(aPosition, 1.0);
    vec3 p = viewPosition.xyz;
    vec3 n = normalize(uNormalMatrix * aNormal);

    vec3 l = normalize(-uLightDirection);

    vec3 ambient = uKa * uLightAmbient;

    float nDotL = max(dot(n, l), 0.0);
    vec3 diffuse = uKd * uLightDiffuse * nDotL;

    vColour = ambient + diffuse;
    gl_Position = uProjectionMatrix * viewPosition;
}
