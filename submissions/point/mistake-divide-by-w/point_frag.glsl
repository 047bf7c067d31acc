#version 330 core
in vec3 vPosition;
in vec3 vNormal;
uniform vec3 uKa, uKd, uKs;
uniform float uShininess;
uniform vec3 uLightAmbient, uLightDiffuse, uLightSpecular;
uniform vec3 uLightPosition;
out vec4 fragColor;
void main() {
    vec3 n = normalize(vNormal);
    vec3 l = normalize(uLightPosition - vPosition);
    vec3 v = normalize(-vPosition);
    float nl = dot(n, l);
    vec3 c = uKa * uLightAmbient + uKd * uLightDiffuse * max(nl, 0.0);
    if (nl > 0.0) c += uKs * uLightSpecular * pow(max(dot(reflect(-l, n), v), 0.0), uShininess);
    fragColor = vec4(c, 1.0);
}
