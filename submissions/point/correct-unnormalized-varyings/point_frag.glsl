#version 330 core

// Point light - fragment shader

in vec3 vToLight;
in vec3 vToEye;
in vec3 vNormal;

uniform vec3 uKa;
uniform vec3 uKd;
uniform vec3 uKs;
uniform float uShininess;

uniform vec3 uLightAmbient;
uniform vec3 uLightDiffuse;
uniform vec3 uLightSpecular;

out vec4 fragColor;

void main() {
    vec3 n = normalize(vNormal);
    vec3 l = normalize(vToLight);
    vec3 v = normalize(vToEye);

    float nl = dot(n, l);
    vec3 colour = uKa * uLightAmbient + uKd * uLightDiffuse * max(nl, 0.0);
    if (nl > 0.0) {
        vec3 r = reflect(-l, n);
        colour += uKs * uLightSpecular * pow(max(dot(r, v), 0.0), uShininess);
    }
    fragColor = vec4(colour, 1.0);
}
