#version 330 core

// Gouraud shading - vertex shader

layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;

uniform mat4 uProjectionMatrix;
uniform mat4 uModelViewMatrix;
uniform mat3 uNormalMatrix;

uniform vec3 uKa;
uniform vec3 uKd;
uniform vec3 uKs;
uniform float uShininess;

uniform vec3 uLightAmbient;
uniform vec3 uLightDiffuse;
uniform vec3 uLightSpecular;
uniform vec3 uLightPosition;

out vec3 vAmbient;
out vec3 vDiffuse;
out vec3 vSpecular;

void main() {
    vec4 p = uModelViewMatrix * vec4(aPosition, 1.0);
    vec3 n = normalize(uNormalMatrix * aNormal);
    vec3 l = normalize(uLightPosition - p.xyz);
    vec3 v = normalize(-p.xyz);

    float nl = dot(n, l);
    vAmbient = uKa * uLightAmbient;
    vDiffuse = uKd * uLightDiffuse * max(nl, 0.0);
    vSpecular = vec3(0.0);
    if (nl > 0.0)
        vSpecular = uKs * uLightSpecular * pow(max(dot(reflect(-l, n), v), 0.0), uShininess);

    gl_Position = uProjectionMatrix * p;
}
