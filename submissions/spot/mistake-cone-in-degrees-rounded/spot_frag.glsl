#version 330 core
// A student's spot light that turns the angle off the axis into degrees with a rounded constant,
// 180 / 3.14, and compares it with the cutoff, which the framework gives as a cosine.
in vec3 vPosition;
in vec3 vNormal;
uniform vec3 uKa, uKd, uKs;
uniform float uShininess;
uniform vec3 uLightAmbient, uLightDiffuse, uLightSpecular;
uniform vec3 uLightPosition, uLightDirection;
uniform float uSpotCosCutoff, uSpotExponent;
out vec4 fragColor;

const float TO_DEGREES = 180.0 / 3.14;

void main() {
    vec3 N = normalize(vNormal);
    vec3 L = normalize(uLightPosition - vPosition);
    vec3 V = normalize(-vPosition);
    vec3 D = normalize(uLightDirection);
    float cosAngle = dot(-L, D);
    float angle = acos(cosAngle) * TO_DEGREES;
    float spot = 0.0;
    if (angle < uSpotCosCutoff) spot = pow(max(cosAngle, 0.0), uSpotExponent);
    float lambert = max(dot(N, L), 0.0);
    vec3 ambient = uKa * uLightAmbient;
    vec3 diffuse = uKd * uLightDiffuse * lambert;
    vec3 specular = vec3(0.0);
    if (lambert > 0.0) specular = uKs * uLightSpecular * pow(max(dot(reflect(-L, N), V), 0.0), uShininess);
    fragColor = vec4(ambient + spot * (diffuse + specular), 1.0);
}
