#version 330 core

// Emission and a point light - fragment shader

in vec3 vPosition;
in vec3 vNormal;

uniform vec3 uKe;
uniform vec3 uKa;
uniform vec3 uKd;
uniform vec3 uKs;
uniform float uShininess;

uniform vec3 uLightAmbient;
uniform vec3 uLightDiffuse;
uniform vec3 uLightSpecular;
uniform vec3 uLightPosition;

out vec4 fragColor;

void main() {
    vec3 n = normalize(vNormal);
    vec3 l = normalize(uLightPosition - vPosition);
    vec3 v = normalize(-vPosition);

    vec3 colour = uKa * uLightAmbient;
    float nl = dot(n, l);
    if (nl > 0.0) {
        colour += uKd * uLightDiffuse * nl;
        vec3 r = 2.0 * nl * n - l;
        colour += uKs * uLightSpecular * pow(max(dot(r, v), 0.0), uShininess);
    }
    colour += uKe;
    fragColor = vec4(colour, 1.0);
}
