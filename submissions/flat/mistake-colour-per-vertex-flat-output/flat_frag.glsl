#version 330 core
flat in vec3 faceColour;
out vec4 fragColor;
void main() { fragColor = vec4(faceColour, 1.0); }
