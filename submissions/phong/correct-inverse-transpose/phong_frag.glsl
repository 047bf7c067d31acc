#version 330 core

// Fragment shader: Phong lighting assignment

in vec3 positionVS;
in vec3 normalVS;

uniform vec3 uKa, uKd, uKs;
uniform float uShininess;
uniform vec3 uLightAmbient, uLightDiffuse, uLightSpecular;
uniform vec3 uLightDirection;

out vec4 outColor;

void main() {
    vec3 N = normalize(normalVS);
    vec3 L = normalize(-uLightDirection);
    vec3 V = normalize(-positionVS);
    vec3 R = reflect(-L, N);

    float NdotL = dot(N, L);
    float RdotV = max(dot(R, V), 0.0);

    vec3 Ia = uLightAmbient * uKa;
    vec3 Id = uLightDiffuse * uKd * max(NdotL, 0.0);
    vec3 Is = NdotL > 0.0 ? uLightSpecular * uKs * pow(RdotV, uShininess) : vec3(0.0);

    outColor = vec4(Ia + Id + Is, 1.0);
}
