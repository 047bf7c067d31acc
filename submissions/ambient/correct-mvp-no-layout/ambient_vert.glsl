#version 330 core

// Vertex shader: just puts the vertex on screen.

in vec3 aPosition;

uniform mat4 uModelViewMatrix;
uniform mat4 uProjectionMatrix;

void main()
{
    mat4 mvp = uProjectionMatrix * uModelViewMatrix;
    gl_Position = mvp * vec4(aPosition, 1.0);
}
