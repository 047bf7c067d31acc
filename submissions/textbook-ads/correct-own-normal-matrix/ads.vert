#version 410

layout (location = 0) in vec3 VertexPosition;
layout (location = 1) in vec3 VertexNormal;

out vec3 Position;
out vec3 Normal;

uniform mat4 ModelViewMatrix;
uniform mat4 MVP;

void main() {
    // The normal matrix, computed here instead of read from NormalMatrix.
    mat3 normalMatrix = transpose(inverse(mat3(ModelViewMatrix)));
    Normal = normalize(normalMatrix * VertexNormal);
    Position = (ModelViewMatrix * vec4(VertexPosition, 1.0)).xyz;
    gl_Position = MVP * vec4(VertexPosition, 1.0);
}
