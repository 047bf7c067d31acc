#version 330 core
out vec4 c;
#line 5 7
void main() { c = vec4(1.0) }
