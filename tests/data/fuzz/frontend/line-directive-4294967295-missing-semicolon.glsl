#version 330 core
#line 4294967295
out vec4 c;
void main() {
  vec3 a = vec3(1.0)
  c = vec4(a, 1.0);
}
