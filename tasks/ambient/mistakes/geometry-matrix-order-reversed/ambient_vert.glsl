#version 330 core

// Ambient lighting: vertex shader.
//
// Ambient light reaches every point of the surface equally, whatever the surface's
// orientation, so this shader needs no normal and passes nothing to the fragment
// shader. Its only job is to place the vertex on screen.

// Object-space vertex position.
layout(location = 0) in vec3 aPosition;

uniform mat4 uProjectionMatrix; // view space -> clip space
uniform mat4 uModelViewMatrix;  // object space -> view space

void main() {
    // Object space -> view space -> clip space. The matrices apply right to left.
    // MISTAKE (geometry.matrix_order_reversed): see mistake.toml
    gl_Position = uModelViewMatrix * uProjectionMatrix * vec4(aPosition, 1.0);
}
