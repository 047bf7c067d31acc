#version 330 core

// Vertex shader for the diffuse assignment.

layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;

uniform mat4 uProjectionMatrix;
uniform mat4 uModelViewMatrix;

out vec3 viewPos;
out vec3 viewNormal;

void main() {
    mat3 normalMatrix = transpose(inverse(mat3(uModelViewMatrix)));
    vec4 pos = uModelViewMatrix * vec4(aPosition, 1.0);
    viewPos = pos.xyz;
    viewNormal = normalMatrix * aNormal;
    gl_Position = uProjectionMatrix * pos;
}
