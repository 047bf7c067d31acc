#version 330 core

// Diffuse shading - fragment shader

in VertexData {
    vec3 position;
    vec3 normal;
} fIn;

uniform vec3 uKa;
uniform vec3 uKd;
uniform vec3 uLightAmbient;
uniform vec3 uLightDiffuse;
uniform vec3 uLightDirection;

out vec4 fragColor;

void main() {
    vec3 n = normalize(fIn.normal);
    vec3 l = normalize(-uLightDirection);

    vec3 ambient = uKa * uLightAmbient;
    vec3 diffuse = uKd * uLightDiffuse * max(dot(n, l), 0.0);

    fragColor = vec4(ambient + diffuse, 1.0);
}
