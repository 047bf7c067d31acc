#version 330 core

// Diffuse shading, directional light - fragment shader

in vec3 vNormal;

uniform vec3 uKa;
uniform vec3 uKd;

uniform vec3 uLightAmbient;
uniform vec3 uLightDiffuse;
uniform vec3 uLightDirection;

out vec4 fragColor;

void main() {
    vec3 normal = normalize(vNormal);
    vec3 toLight = normalize(-uLightDirection);

    vec3 color = vec3(0.0);

    float cosTheta = dot(normal, toLight);
    if (cosTheta > 0.0) {
        color += uKd * uLightDiffuse * cosTheta;
    }

    color += uKa * uLightAmbient;

    fragColor = vec4(color, 1.0);
}
