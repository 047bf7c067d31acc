#version 330 core

// Phong lighting with emission and a point light: vertex shader.
//
// Lighting is computed per fragment (Phong shading), in view space (the camera sits at
// the origin and looks down -Z). This shader transforms the vertex into view space and
// hands the view-space position and normal to the fragment shader, which interpolates
// them across each triangle.

layout(location = 0) in vec3 aPosition; // object-space position
layout(location = 1) in vec3 aNormal;   // object-space unit normal

uniform mat4 uProjectionMatrix; // view space -> clip space
uniform mat4 uModelViewMatrix;  // object space -> view space
uniform mat3 uNormalMatrix;     // inverse transpose of the upper-left 3x3 of uModelViewMatrix

out vec3 vPosition; // view-space position: the fragment shader needs it for l and v
out vec3 vNormal;   // view-space normal, not normalized here

void main() {
    vec4 viewPosition = uModelViewMatrix * vec4(aPosition, 1.0);
    vPosition = viewPosition.xyz;

    // Normals are not transformed like positions: under a non-uniform scale the
    // model-view matrix would tilt them off the surface. The normal matrix keeps them
    // perpendicular to it. It may change their length, so the fragment shader
    // normalizes.
    vNormal = uNormalMatrix * aNormal;

    gl_Position = uProjectionMatrix * viewPosition;
}
