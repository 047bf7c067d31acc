#version 330 core

// Diffuse shading - vertex shader

layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;

uniform mat4 uProjectionMatrix;
uniform mat4 uModelViewMatrix;
uniform mat3 uNormalMatrix;

out VertexData {
    vec3 position;
    vec3 normal;
} vOut;

void main() {
    vec4 viewPosition = uModelViewMatrix * vec4(aPosition, 1.0);
    vOut.position = viewPosition.xyz;
    vOut.normal = uNormalMatrix * aNormal;
    gl_Position = uProjectionMatrix * viewPosition;
}
