#version 330 core

// Headlight shader - vertex shader

layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;

uniform mat4 uProjectionMatrix;
uniform mat4 uModelViewMatrix;
uniform mat3 uNormalMatrix;

out VertexData {
    vec3 position;
    vec3 normal;
} v_out;

void main() {
    vec4 p = uModelViewMatrix * vec4(aPosition, 1.0);
    v_out.position = p.xyz;
    v_out.normal = uNormalMatrix * aNormal;
    gl_Position = uProjectionMatrix * p;
}
