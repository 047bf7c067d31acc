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
// MISTAKE (diffuse.light_normalized_per_vertex): see mistake.toml
uniform vec3 uLightPosition;

out vec3 vPosition; // view-space position: the face normal, l and v come from it
// MISTAKE (diffuse.light_normalized_per_vertex): see mistake.toml
out vec3 vLight;

void main() {
    vec4 viewPosition = uModelViewMatrix * vec4(aPosition, 1.0);
    vPosition = viewPosition.xyz;
    // MISTAKE (diffuse.light_normalized_per_vertex): see mistake.toml
    vLight = normalize(uLightPosition - viewPosition.xyz);
    gl_Position = uProjectionMatrix * viewPosition;
}
