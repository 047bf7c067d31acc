#version 410

// "OpenGL 4 Shading Language Cookbook", the ADS (Phong) chapter, per fragment: vertex shader.
//
// Lighting happens in eye (view) space: the camera sits at the origin and looks down -Z.
// This shader hands the eye-space position and normal to the fragment shader, which
// evaluates the Phong model for every fragment.

layout (location = 0) in vec3 VertexPosition; // object-space position
layout (location = 1) in vec3 VertexNormal;   // object-space unit normal

out vec3 Position; // eye-space position
out vec3 Normal;   // eye-space normal

uniform mat4 ModelViewMatrix;  // object space -> eye space
uniform mat3 NormalMatrix;     // inverse transpose of the upper-left 3x3 of ModelViewMatrix
uniform mat4 ProjectionMatrix; // eye space -> clip space
uniform mat4 MVP;              // ProjectionMatrix * ModelViewMatrix

void main() {
    // Normals are turned by the normal matrix, which keeps them perpendicular to the
    // surface under a non-uniform scale.
    Normal = normalize(NormalMatrix * VertexNormal);
    Position = (ModelViewMatrix * vec4(VertexPosition, 1.0)).xyz;
    gl_Position = MVP * vec4(VertexPosition, 1.0);
}
