#version 330 core

// Ambient - vertex shader

layout(location = 0) in vec3 aPosition;

uniform mat4 uProjectionMatrix;
uniform mat4 uModelViewMatrix;

out VertexData {
    vec3 position;
} vOut;

void main() {
    vec4 viewPos = uModelViewMatrix * vec4(aPosition, 1.0);
    vOut.position = viewPos.xyz;
    gl_Position = uProjectionMatrix * viewPos;
}
