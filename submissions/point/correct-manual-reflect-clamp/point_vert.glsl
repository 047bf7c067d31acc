#version 330 core

// Phong with a point light - vertex shader

layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;

uniform mat4 uProjectionMatrix;
uniform mat4 uModelViewMatrix;
uniform mat3 uNormalMatrix;

out vec3 position;
out vec3 normal;

void main() {
    position = (uModelViewMatrix * vec4(aPosition, 1.0)).xyz;
    normal = uNormalMatrix * aNormal;
    gl_Position = uProjectionMatrix * uModelViewMatrix * vec4(aPosition, 1.0);
}
