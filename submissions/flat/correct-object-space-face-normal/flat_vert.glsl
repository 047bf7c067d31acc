#version 330 core

// Flat shading - vertex shader

layout(location = 0) in vec3 aPosition;

uniform mat4 uProjectionMatrix;
uniform mat4 uModelViewMatrix;

out vec3 vViewPos;
out vec3 vObjPos;

void main() {
    vec4 p = uModelViewMatrix * vec4(aPosition, 1.0);
    vViewPos = p.xyz;
    vObjPos = aPosition;
    gl_Position = uProjectionMatrix * p;
}
