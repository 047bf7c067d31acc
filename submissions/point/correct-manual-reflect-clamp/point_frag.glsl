#version 330 core

// Phong with a point light - fragment shader

in vec3 position;
in vec3 normal;

uniform vec3 uKa;
uniform vec3 uKd;
uniform vec3 uKs;
uniform float uShininess;

uniform vec3 uLightAmbient;
uniform vec3 uLightDiffuse;
uniform vec3 uLightSpecular;
uniform vec3 uLightPosition;

out vec4 outColour;

void main() {
    vec3 N = normalize(normal);
    vec3 L = normalize(uLightPosition - position);
    vec3 E = normalize(-position);

    vec3 diffuse = vec3(0.0);
    vec3 specular = vec3(0.0);
    float lambert = dot(N, L);
    if (lambert > 0.0) {
        diffuse = uKd * uLightDiffuse * lambert;
        vec3 R = 2.0 * dot(N, L) * N - L;
        specular = uKs * uLightSpecular * pow(clamp(dot(R, E), 0.0, 1.0), uShininess);
    }
    vec3 colour = specular + diffuse + uKa * uLightAmbient;
    outColour = vec4(clamp(colour, 0.0, 1.0), 1.0);
}
