#version 330 core

// Blinn-Phong shading, point light - fragment shader

in vec3 vPosition;
in vec3 vNormal;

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
    vec3 n = normalize(vNormal);

    vec3 l = normalize(uLightPosition - vPosition);

    vec3 v = normalize(-vPosition);

    vec3 ambient = uKa * uLightAmbient;

    float nDotL = dot(n, l);
    vec3 diffuse = uKd * uLightDiffuse * max(nDotL, 0.0);

    vec3 specular = vec3(0.0);
    if (nDotL > 0.0) {
        vec3 h = l + v;

        float nDotH = max(dot(n, h), 0.0);
        specular = uKs * uLightSpecular * pow(nDotH, uShininess);
    }

    fragColor = vec4(ambient + diffuse + specular, 1.0);
}
