#version 330 core

// Ambient - vertex shader (passes position and normal on for later tasks)

layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;

uniform mat4 uProjectionMatrix;
uniform mat4 uModelViewMatrix;
uniform mat3 uNormalMatrix;

out vec3 fragPosition;
out vec3 fragNormal;

void main() {
    vec4 p = uModelViewMatrix * vec4(aPosition, 1.0);
    fragPosition = p.xyz;
    fragNormal = uNormalMatrix * aNormal;
    gl_Position = uProjectionMatrix * p;
}
