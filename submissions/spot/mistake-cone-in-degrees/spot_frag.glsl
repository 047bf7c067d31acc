#version 330 core
// A student's spot light that measures the angle off the axis in degrees and compares it with
// the cutoff, which the framework gives as a cosine: only points within a degree of the axis
// are inside the cone.
in vec3 vPosition;
in vec3 vNormal;
uniform vec3 uKa, uKd, uKs;
uniform float uShininess;
uniform vec3 uLightAmbient, uLightDiffuse, uLightSpecular;
uniform vec3 uLightPosition, uLightDirection;
uniform float uSpotCosCutoff, uSpotExponent;
out vec4 fragColor;

void main() {
    vec3 N = normalize(vNormal);
    vec3 L = normalize(uLightPosition - vPosition);
    vec3 V = normalize(-vPosition);
    float c = dot(-L, normalize(uLightDirection));
    float angle = degrees(acos(clamp(c, -1.0, 1.0)));
    float s = angle <= uSpotCosCutoff ? pow(max(c, 0.0), uSpotExponent) : 0.0;
    float lambert = max(dot(N, L), 0.0);
    vec3 colour = uKa * uLightAmbient + s * uKd * uLightDiffuse * lambert;
    if (lambert > 0.0)
        colour += s * uKs * uLightSpecular * pow(max(dot(reflect(-L, N), V), 0.0), uShininess);
    fragColor = vec4(colour, 1.0);
}
