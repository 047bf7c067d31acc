#version 330 core

// Gouraud shading, point light - vertex shader
// MISTAKE (diffuse.per_vertex): see mistake.toml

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

VERTEX_COLOUR out vec3 vColour;

void main() {
    vec4 viewPosition = uModelViewMatrix * vec4(aPosition, 1.0);
    vec3 p = viewPosition.xyz;

    vec3 n = normalize(uNormalMatrix * aNormal);

    vec3 l = normalize(uLightPosition - p);
    vec3 v = normalize(-p);

    vec3 ambient = uKa * uLightAmbient;

    float nDotL = dot(n, l);
    vec3 diffuse = uKd * uLightDiffuse * max(nDotL, 0.0);

    vec3 specular = vec3(0.0);
    if (nDotL > 0.0) {
        vec3 r = reflect(-l, n);

        float rDotV = max(dot(r, v), 0.0);
        specular = uKs * uLightSpecular * pow(rDotV, uShininess);
    }

    vColour = ambient + diffuse + specular;

    gl_Position = uProjectionMatrix * viewPosition;
}
