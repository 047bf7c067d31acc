#version 330 core

// The course framework's stock vertex shader, lit as in the phong task: it reads the texture
// coordinates the framework feeds at location 2 (and passes them on, unused), and takes the
// normal as a vec4, whose w the framework gives as 0: a direction, which no translation moves.

layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec4 aNormal;
layout(location = 2) in vec2 aTexCoord;

uniform mat4 uProjectionMatrix;
uniform mat4 uModelViewMatrix;
uniform mat3 uNormalMatrix;

out vec3 vPosition;
out vec3 vNormal;
out vec2 vTexCoord;

void main() {
    vec4 viewPosition = uModelViewMatrix * vec4(aPosition, 1.0);
    vPosition = viewPosition.xyz;
    // With w = 0 the translation column of the model-view matrix adds nothing; with w = 1
    // it would tilt every normal.
    vNormal = uNormalMatrix * aNormal.xyz + (uModelViewMatrix * vec4(0.0, 0.0, 0.0, aNormal.w)).xyz;
    vTexCoord = aTexCoord;
    gl_Position = uProjectionMatrix * viewPosition;
}
