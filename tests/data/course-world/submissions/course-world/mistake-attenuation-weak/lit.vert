#version 330 core

// Another course's convention: lighting in world space, the matrices apart, attributes by
// location (as in learnopengl.com). The world-space position and normal go to the fragment
// shader.

layout(location = 0) in vec3 inPosition;
layout(location = 1) in vec3 inNormal;

uniform mat4 uModel;
uniform mat4 uView;
uniform mat4 uProjection;
uniform mat3 uNormalToWorld;  // inverse transpose of the model matrix's upper 3x3

out vec3 vWorldPosition;
out vec3 vWorldNormal;

void main() {
    vec4 world = uModel * vec4(inPosition, 1.0);
    vWorldPosition = world.xyz;
    vWorldNormal = uNormalToWorld * inNormal;
    gl_Position = uProjection * uView * world;
}
