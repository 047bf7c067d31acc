#version 330 core

// Emission and a point light - fragment shader

in vec3 vToLight;
in vec3 vToEye;
in vec3 vNormal;

uniform vec3 uKe;
uniform vec3 uKa;
uniform vec3 uKd;
uniform vec3 uKs;
uniform float uShininess;

uniform vec3 uLightAmbient;
uniform vec3 uLightDiffuse;
uniform vec3 uLightSpecular;

out vec4 fragColor;

void main() {
    vec3 N = normalize(vNormal);
    vec3 L = normalize(vToLight);
    vec3 V = normalize(vToEye);

    vec3 result = uKe + uKa * uLightAmbient;
    float NdotL = dot(N, L);
    result += uKd * uLightDiffuse * max(NdotL, 0.0);
    if (NdotL > 0.0) {
        vec3 R = reflect(-L, N);
        result += uKs * uLightSpecular * pow(max(dot(R, V), 0.0), uShininess);
    }
    fragColor = vec4(min(result, vec3(1.0)), 1.0);
}
