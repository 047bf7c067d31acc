#version 330 core

// Phong shading, spot light - fragment shader

in vec3 vPosition;
in vec3 vNormal;

uniform vec3 uKa;
uniform vec3 uKd;
uniform vec3 uKs;
uniform float uShininess;

uniform vec3 uLightAmbient;
uniform vec3 uLightDiffuse;
uniform vec3 uLightSpecular;
uniform vec3 uLightPosition;
uniform vec3 uLightDirection;
uniform float uSpotCosCutoff;
uniform float uSpotExponent;

out vec4 fragColor;

void main() {
    vec3 n = normalize(vNormal);

    vec3 l = normalize(uLightPosition - vPosition);

    vec3 v = normalize(-vPosition);

    vec3 d = normalize(uLightDirection);
    float c = dot(-l, d);
    float spot = 0.0;
    if (acos(c) <= uSpotCosCutoff) {
        spot = pow(max(c, 0.0), uSpotExponent);
    }

    vec3 ambient = uKa * uLightAmbient;

    float nDotL = dot(n, l);
    vec3 diffuse = spot * uKd * uLightDiffuse * max(nDotL, 0.0);

    vec3 specular = vec3(0.0);
    if (nDotL > 0.0) {
        vec3 r = reflect(-l, n);

        float rDotV = max(dot(r, v), 0.0);
        specular = spot * uKs * uLightSpecular * pow(rDotV, uShininess);
    }

    fragColor = vec4(ambient + diffuse + specular, 1.0);
}
