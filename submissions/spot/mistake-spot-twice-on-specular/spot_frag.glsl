#version 330 core
// A student's spot light: the cone factor is folded into the light's specular colour and then
// applied again to the highlight, so the highlight is dimmed twice.
in vec3 vPosition;
in vec3 vNormal;
uniform vec3 uKa, uKd, uKs;
uniform float uShininess;
uniform vec3 uLightAmbient, uLightDiffuse, uLightSpecular;
uniform vec3 uLightPosition, uLightDirection;
uniform float uSpotCosCutoff, uSpotExponent;
out vec4 fragColor;

float spotFactor(vec3 toLight) {
    float c = dot(-toLight, normalize(uLightDirection));
    return c < uSpotCosCutoff ? 0.0 : pow(max(c, 0.0), uSpotExponent);
}

void main() {
    vec3 N = normalize(vNormal);
    vec3 L = normalize(uLightPosition - vPosition);
    vec3 V = normalize(-vPosition);
    float s = spotFactor(L);
    vec3 specLight = s * uLightSpecular;   // already spotted here...
    float lambert = max(dot(N, L), 0.0);
    vec3 colour = uKa * uLightAmbient + s * uKd * uLightDiffuse * lambert;
    if (lambert > 0.0) {
        float rv = max(dot(reflect(-L, N), V), 0.0);
        colour += s * uKs * specLight * pow(rv, uShininess);  // ...and again here
    }
    fragColor = vec4(colour, 1.0);
}
