#version 410 core

layout (location = 0) in vec3 VertexPosition;
layout (location = 1) in vec3 VertexNormal;

out vec3 Position;
out vec3 Normal;

uniform mat4 ModelViewMatrix;
uniform mat3 NormalMatrix;
uniform mat4 ProjectionMatrix;
uniform mat4 MVP;

void main() {
    vec4 eyePosition = ModelViewMatrix * vec4(VertexPosition, 1.0);
    Position = eyePosition.xyz;
    Normal = NormalMatrix * VertexNormal;         // normalized in the fragment shader
    gl_Position = ProjectionMatrix * eyePosition;  // the same as MVP * vec4(VertexPosition, 1.0)
}
