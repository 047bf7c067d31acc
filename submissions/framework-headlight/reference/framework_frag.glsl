#version 330 core

// The lecture's lighting under a headlight: a white light at the camera, so no uniform places
// it or gives its colour.
//
//     result   = (ambient + diffuse + specular) * uColor
//     ambient  = uAmbientStrength * lightColor
//     diffuse  = max(n . l, 0) * lightColor
//     specular = uSpecularStrength * max(v . r, 0)^uShininess * lightColor
//
// In view space the camera is at the origin, and so is the light: l = v = normalize(-p).

uniform vec3 uColor;            // the object's colour
uniform float uAmbientStrength;
uniform float uSpecularStrength;
uniform float uShininess;

in VertexData {
    vec3 position;
    vec3 normal;
    vec2 textureCoord;
} f_in;

out vec3 fb_color;

const vec3 lightColor = vec3(1.0); // the headlight is white

void main() {
    vec3 ambient = uAmbientStrength * lightColor;

    vec3 norm = normalize(f_in.normal);
    // From the surface toward the light, which sits at the camera.
    vec3 lightDir = normalize(-f_in.position);
    float diff = max(dot(norm, lightDir), 0.0);
    vec3 diffuse = diff * lightColor;

    vec3 viewDir = normalize(-f_in.position);
    vec3 reflectDir = reflect(-lightDir, norm);
    float spec = pow(max(dot(viewDir, reflectDir), 0.0), uShininess);
    vec3 specular = uSpecularStrength * spec * lightColor;

    fb_color = (ambient + diffuse + specular) * uColor;
}
