#version 330 core

// Headlight shader - fragment shader

in VertexData {
    vec3 position;
    vec3 normal;
} f_in;

uniform vec3 uKd;

out vec4 fragColor;

void main() {
    vec3 N = normalize(f_in.normal);
    vec3 V = normalize(-f_in.position);
    float t = abs(dot(N, V));
    fragColor = vec4(uKd * (0.25 + 0.75 * t), 1.0);
}
