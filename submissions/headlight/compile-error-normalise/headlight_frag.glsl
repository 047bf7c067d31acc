#version 330 core

// Headlight shader - fragment shader

in vec3 vPosition;
in vec3 vNormal;

uniform vec3 uKd;

out vec4 fragColor;

void main() {
    vec3 n = normalise(vNormal);

    vec3 v = normalize(-vPosition);

    float facing = abs(dot(n, v));

    vec3 colour = mix(uKd / 4.0, uKd, facing);

    fragColor = vec4(colour, 1.0);
}
