#version 330 core
// A student's flat shading that takes the face normal from the derivatives of the position in
// centimetres (the view-space position times 100) and never normalizes it.
in vec3 vPosition;
uniform vec3 uKa, uKd, uKs;
uniform float uShininess;
uniform vec3 uLightAmbient, uLightDiffuse, uLightSpecular;
uniform vec3 uLightPosition;
out vec4 fragColor;

void main() {
    vec3 p = vPosition * 100.0;
    vec3 n = cross(dFdx(p), dFdy(p));
    vec3 l = normalize(uLightPosition - vPosition);
    vec3 v = normalize(-vPosition);
    float nl = dot(n, l);
    vec3 colour = uKa * uLightAmbient + uKd * uLightDiffuse * max(nl, 0.0);
    if (nl > 0.0) colour += uKs * uLightSpecular * pow(max(dot(reflect(-l, n), v), 0.0), uShininess);
    fragColor = vec4(colour, 1.0);
}
