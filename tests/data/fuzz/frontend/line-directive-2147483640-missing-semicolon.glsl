#version 330 core
#line 2147483640
out vec4 c;
void main() {
  vec3 a = vec3(1.0)
  c = vec4(a, 1.0);
}
