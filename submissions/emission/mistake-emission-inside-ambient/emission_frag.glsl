#version 330 core
// A student's emissive material that adds the emission to the ambient reflectance, so the
// glow is multiplied by the ambient light instead of standing on its own.
in vec3 vPosition;
in vec3 vNormal;
uniform vec3 uKe, uKa, uKd, uKs;
uniform float uShininess;
uniform vec3 uLightAmbient, uLightDiffuse, uLightSpecular;
uniform vec3 uLightPosition;
out vec4 fragColor;

void main() {
    vec3 N = normalize(vNormal);
    vec3 L = normalize(uLightPosition - vPosition);
    vec3 V = normalize(-vPosition);
    float nl = dot(N, L);
    vec3 colour = (uKa + uKe) * uLightAmbient + uKd * uLightDiffuse * max(nl, 0.0);
    if (nl > 0.0) colour += uKs * uLightSpecular * pow(max(dot(reflect(-L, N), V), 0.0), uShininess);
    fragColor = vec4(colour, 1.0);
}
