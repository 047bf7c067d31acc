#version 330 core
// A student's two-sided lighting: the normal is turned around on triangles that face away on
// screen. On a mirrored model every triangle is wound the other way, so every normal is flipped.
in vec3 vPosition;
in vec3 vNormal;
uniform vec3 uKa, uKd, uKs;
uniform float uShininess;
uniform vec3 uLightAmbient, uLightDiffuse, uLightSpecular;
uniform vec3 uLightDirection;
out vec4 fragColor;

void main() {
    vec3 n = normalize(vNormal);
    if (!gl_FrontFacing) n = -n;  // light the back of the surface too
    vec3 l = normalize(-uLightDirection);
    vec3 v = normalize(-vPosition);
    float nl = dot(n, l);
    vec3 colour = uKa * uLightAmbient + uKd * uLightDiffuse * max(nl, 0.0);
    if (nl > 0.0) colour += uKs * uLightSpecular * pow(max(dot(reflect(-l, n), v), 0.0), uShininess);
    fragColor = vec4(colour, 1.0);
}
