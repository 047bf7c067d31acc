#version 330 core

// Flat shading - fragment shader

in vec3 vPosition;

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
    vec3 v = normalize(-vPosition);
    vec3 n = normalize(cross(dFdy(vPosition), dFdx(vPosition)));
    if (dot(n, v) < 0.0) n = -n;
    vec3 l = normalize(uLightPosition - vPosition);

    float nl = dot(n, l);
    vec3 colour = uKa * uLightAmbient + uKd * uLightDiffuse * max(nl, 0.0);
    if (nl > 0.0) {
        vec3 r = reflect(-l, n);
        colour += uKs * uLightSpecular * pow(max(dot(r, v), 0.0), uShininess);
    }
    fragColor = vec4(colour, 1.0);
}
