#version 330 core

// Flat shading - fragment shader

in vec3 vViewPos;
in vec3 vObjPos;

uniform mat3 uNormalMatrix;
uniform vec3 uKa;
uniform vec3 uKd;
uniform vec3 uKs;
uniform float uShininess;

uniform vec3 uLightAmbient;
uniform vec3 uLightDiffuse;
uniform vec3 uLightSpecular;
uniform vec3 uLightPosition;

out vec4 fragColor;

void main() {
    vec3 faceNormal = cross(dFdx(vObjPos), dFdy(vObjPos));
    // cross(M a, M b) = det(M) M^-T (a x b): a mirrored model (det < 0) turns it inward.
    vec3 n = sign(determinant(uNormalMatrix)) * normalize(uNormalMatrix * faceNormal);
    vec3 l = normalize(uLightPosition - vViewPos);
    vec3 v = normalize(-vViewPos);

    vec3 ambient = uKa * uLightAmbient;
    float nDotL = dot(n, l);
    vec3 diffuse = uKd * uLightDiffuse * max(nDotL, 0.0);
    vec3 specular = vec3(0.0);
    if (nDotL > 0.0) {
        specular = uKs * uLightSpecular * pow(max(dot(reflect(-l, n), v), 0.0), uShininess);
    }
    fragColor = vec4(ambient + diffuse + specular, 1.0);
}
