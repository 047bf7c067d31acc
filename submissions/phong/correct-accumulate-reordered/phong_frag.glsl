#version 330 core

// Phong shading, directional light - fragment shader

in vec3 vPosition;
in vec3 vNormal;

uniform vec3 uKa;
uniform vec3 uKd;
uniform vec3 uKs;
uniform float uShininess;

uniform vec3 uLightAmbient;
uniform vec3 uLightDiffuse;
uniform vec3 uLightSpecular;
uniform vec3 uLightDirection;

out vec4 fragColor;

void main() {
    vec3 normal = normalize(vNormal);
    vec3 lightDir = normalize(-uLightDirection);
    vec3 viewDir = normalize(-vPosition);

    vec3 color = vec3(0.0);

    float lambert = dot(normal, lightDir);
    if (lambert > 0.0) {
        vec3 reflected = reflect(-lightDir, normal);
        float spec = pow(max(dot(reflected, viewDir), 0.0), uShininess);
        color += uKs * uLightSpecular * spec;
        color += uKd * uLightDiffuse * lambert;
    }

    color += uKa * uLightAmbient;

    fragColor = vec4(color, 1.0);
}
