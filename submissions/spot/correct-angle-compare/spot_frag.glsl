#version 330 core

// Spot light - fragment shader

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

float spotFactor(vec3 l) {
    vec3 axis = normalize(uLightDirection);
    float cosAngle = dot(-l, axis);
    float angle = acos(clamp(cosAngle, -1.0, 1.0));
    float cutoffAngle = acos(uSpotCosCutoff);
    if (angle > cutoffAngle) return 0.0;
    return pow(max(cosAngle, 0.0), uSpotExponent);
}

void main() {
    vec3 n = normalize(vNormal);
    vec3 l = normalize(uLightPosition - vPosition);
    vec3 v = normalize(-vPosition);
    float f = spotFactor(l);

    vec3 ambient = uKa * uLightAmbient;
    vec3 diffuse = f * uKd * uLightDiffuse * max(dot(n, l), 0.0);
    vec3 specular = vec3(0.0);
    if (dot(n, l) > 0.0) {
        vec3 r = reflect(-l, n);
        specular = f * uKs * uLightSpecular * pow(max(dot(r, v), 0.0), uShininess);
    }
    fragColor = vec4(ambient + diffuse + specular, 1.0);
}
