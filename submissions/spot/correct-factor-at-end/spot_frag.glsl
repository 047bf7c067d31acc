#version 330 core

// Spot light - fragment shader

in vec3 vPosition;
in vec3 vNormal;
in vec3 vToLight;

uniform vec3 uKa;
uniform vec3 uKd;
uniform vec3 uKs;
uniform float uShininess;

uniform vec3 uLightAmbient;
uniform vec3 uLightDiffuse;
uniform vec3 uLightSpecular;
uniform vec3 uLightDirection;
uniform float uSpotCosCutoff;
uniform float uSpotExponent;

out vec4 fragColor;

void main() {
    vec3 n = normalize(vNormal);
    vec3 l = normalize(vToLight);
    vec3 v = normalize(-vPosition);

    float nDotL = max(dot(n, l), 0.0);
    vec3 diffuse = uKd * uLightDiffuse * nDotL;
    vec3 specular = nDotL > 0.0
        ? uKs * uLightSpecular * pow(max(dot(reflect(-l, n), v), 0.0), uShininess)
        : vec3(0.0);

    // inside the cone the cosine is positive (the cutoff is below 90 degrees)
    float c = dot(-l, normalize(uLightDirection));
    float spot = c >= uSpotCosCutoff ? pow(c, uSpotExponent) : 0.0;

    fragColor = vec4(uKa * uLightAmbient + spot * (diffuse + specular), 1.0);
}
