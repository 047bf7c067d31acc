#version 330 core

// Default shader - vertex shader

layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;

uniform mat4 uProjectionMatrix;
uniform mat4 uModelViewMatrix;

out vec3 fPosition;
out vec3 fNormal;

void main() {
    vec4 eyePos = uModelViewMatrix * vec4(aPosition, 1.0);
    fPosition = eyePos.xyz;
    fNormal = transpose(inverse(mat3(uModelViewMatrix))) * aNormal;
    gl_Position = uProjectionMatrix * eyePos;
}
