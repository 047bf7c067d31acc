#version 330 core

// Flat shading, point light - vertex shader

layout(location = 0) in vec3 aPosition;

uniform mat4 uProjectionMatrix;
uniform mat4 uModelViewMatrix;

out vec3 vPosition;

void main() {
    vec4 viewPosition = uModelViewMatrix * vec4(aPosition, 1.0);
    vPosition = viewPosition.xyz;
    gl_Position = uProjectionMatrix * viewPosition;
}
