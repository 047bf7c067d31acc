#version 330 core

// Vertex shader: Phong lighting assignment

layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;

uniform mat4 uProjectionMatrix;
uniform mat4 uModelViewMatrix;

out vec3 positionVS;
out vec3 normalVS;

void main() {
    mat3 normalMatrix = transpose(inverse(mat3(uModelViewMatrix)));
    vec4 p = uModelViewMatrix * vec4(aPosition, 1.0);
    positionVS = p.xyz;
    normalVS = normalMatrix * aNormal;
    gl_Position = uProjectionMatrix * p;
}
