#version 330 core

// The course framework's stock vertex shader, as it ships: it hands the fragment shader the
// view-space position and normal, and the texture coordinates, in the VertexData block.
//
// Normals are turned by the model-view matrix itself (w = 0 drops the translation). That is
// right only while the model-view matrix has no non-uniform scale, which no scene of this task
// has: the framework's objects are rotated, moved and scaled evenly.

uniform mat4 uProjectionMatrix; // view space -> clip space
uniform mat4 uModelViewMatrix;  // object space -> view space

layout(location = 0) in vec3 aPosition; // object-space position
layout(location = 1) in vec3 aNormal;   // object-space unit normal
layout(location = 2) in vec2 aTexCoord; // texture coordinates

out VertexData {
    vec3 position;     // view space
    vec3 normal;       // view space, unit length
    vec2 textureCoord;
} v_out;

void main() {
    v_out.position = (uModelViewMatrix * vec4(aPosition, 1.0)).xyz;
    v_out.normal = normalize((uModelViewMatrix * vec4(aNormal, 0.0)).xyz);
    v_out.textureCoord = aTexCoord;
    gl_Position = uProjectionMatrix * uModelViewMatrix * vec4(aPosition, 1.0);
}
