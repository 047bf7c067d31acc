#version 330 core
// A student's point light with distance attenuation that the assignment does not ask for: the
// lecture's point light has none, so diffuse and the highlight come out too dark.
in vec3 vPosition;
in vec3 vNormal;
uniform vec3 uKa, uKd, uKs;
uniform float uShininess;
uniform vec3 uLightAmbient, uLightDiffuse, uLightSpecular;
uniform vec3 uLightPosition;
out vec4 fragColor;

void main() {
    vec3 toLight = uLightPosition - vPosition;
    float dist = length(toLight);
    float att = 1.0 / (1.0 + 0.05 * dist + 0.01 * dist * dist);
    vec3 N = normalize(vNormal);
    vec3 L = toLight / dist;
    vec3 V = normalize(-vPosition);
    float nl = dot(N, L);
    vec3 diffuse = att * uKd * uLightDiffuse * max(nl, 0.0);
    vec3 specular = vec3(0.0);
    if (nl > 0.0)
        specular = att * uKs * uLightSpecular * pow(max(dot(reflect(-L, N), V), 0.0), uShininess);
    fragColor = vec4(uKa * uLightAmbient + diffuse + specular, 1.0);
}
