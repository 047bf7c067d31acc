#version 330 core

// Gouraud - vertex shader

layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;

uniform mat4 uProjectionMatrix;
uniform mat4 uModelViewMatrix;

uniform vec3 uKa;
uniform vec3 uKd;
uniform vec3 uKs;
uniform float uShininess;

uniform vec3 uLightAmbient;
uniform vec3 uLightDiffuse;
uniform vec3 uLightSpecular;
uniform vec3 uLightPosition;

out vec3 color;

vec3 phong(vec3 p, vec3 n) {
    vec3 L = normalize(uLightPosition - p);
    vec3 V = normalize(-p);
    float d = dot(n, L);
    vec3 c = uKa * uLightAmbient;
    if (d > 0.0) {
        vec3 R = 2.0 * d * n - L;
        c += uKd * uLightDiffuse * d;
        c += uKs * uLightSpecular * pow(max(dot(R, V), 0.0), uShininess);
    }
    return c;
}

void main() {
    vec3 p = vec3(uModelViewMatrix * vec4(aPosition, 1.0));
    vec3 n = normalize(transpose(inverse(mat3(uModelViewMatrix))) * aNormal);
    color = phong(p, n);
    gl_Position = uProjectionMatrix * vec4(p, 1.0);
}
