#version 330 core

// Flat shading with a point light: vertex shader.
//
// Flat shading lights every triangle with its own face normal, so each triangle looks
// like a flat facet. The face normal is not a vertex attribute: the fragment shader
// derives it from the view-space position, so this shader needs no normal and passes
// only the position on.

layout(location = 0) in vec3 aPosition; // object-space position

uniform mat4 uProjectionMatrix; // view space -> clip space
uniform mat4 uModelViewMatrix;  // object space -> view space

out vec3 vPosition; // view-space position: the face normal, l and v come from it

void main() {
    vec4 viewPosition = uModelViewMatrix * vec4(aPosition, 1.0);
    vPosition = viewPosition.xyz;
    gl_Position = uProjectionMatrix * viewPosition;
    // MISTAKE (diffuse.screen_space_interpolation): see mistake.toml
    gl_Position /= gl_Position.w;
}
