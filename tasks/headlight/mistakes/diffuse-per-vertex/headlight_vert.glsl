#version 330 core

// Headlight shader, lit per vertex - vertex shader
// MISTAKE (diffuse.per_vertex): see mistake.toml

layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;

uniform mat4 uProjectionMatrix;
uniform mat4 uModelViewMatrix;
uniform mat3 uNormalMatrix;
uniform vec3 uKd;

out vec3 vColour;

void main() {
    vec4 viewPosition = uModelViewMatrix * vec4(aPosition, 1.0);
    vec3 p = viewPosition.xyz;
    vec3 n = normalize(uNormalMatrix * aNormal);

    vec3 v = normalize(-p);

    float facing = abs(dot(n, v));

    vec3 colour = mix(uKd / 4.0, uKd, facing);

    vColour = colour;
    gl_Position = uProjectionMatrix * viewPosition;
}
