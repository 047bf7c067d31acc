#version 330 core
// A student's "flat shading": the whole lighting in the vertex shader with the mesh's vertex
// normals, passed on with the flat qualifier so that each triangle takes one vertex's colour.
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
uniform mat4 uProjectionMatrix, uModelViewMatrix;
uniform mat3 uNormalMatrix;
uniform vec3 uKa, uKd, uKs;
uniform float uShininess;
uniform vec3 uLightAmbient, uLightDiffuse, uLightSpecular, uLightPosition;
flat out vec3 faceColour;

void main() {
    vec4 eye = uModelViewMatrix * vec4(aPosition, 1.0);
    vec3 N = normalize(uNormalMatrix * aNormal);
    vec3 L = normalize(uLightPosition - eye.xyz);
    vec3 V = normalize(-eye.xyz);
    float d = max(dot(N, L), 0.0);
    float s = 0.0;
    if (d > 0.0) s = pow(max(dot(reflect(-L, N), V), 0.0), uShininess);
    faceColour = uKa * uLightAmbient + d * uKd * uLightDiffuse + s * uKs * uLightSpecular;
    gl_Position = uProjectionMatrix * eye;
}
