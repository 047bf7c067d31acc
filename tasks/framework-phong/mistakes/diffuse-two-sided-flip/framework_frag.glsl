#version 330 core

// Phong lighting as the lecture writes it: one light colour, scalar strengths, and the object's
// colour multiplying the sum of the three terms.
//
//     result   = (ambient + diffuse + specular) * uColor
//     ambient  = uAmbientStrength * uLightColor
//     diffuse  = max(n . l, 0) * uLightColor
//     specular = uSpecularStrength * max(v . r, 0)^uShininess * uLightColor
//
// All vectors are unit length and in view space (the camera at the origin):
//     n  the surface normal
//     l  from the surface toward the light
//     v  from the surface toward the camera
//     r  -l mirrored about n
// As on the slides, the highlight is not tested against n . l: it may show on the unlit side.

uniform vec3 uColor;            // the object's colour
uniform vec3 uLightColor;       // the light's colour, for every term
uniform vec3 uLightDirection;   // unit vector along which the light travels (view space)
uniform float uAmbientStrength; // how much of the light's colour lights everything alike
uniform float uSpecularStrength;
uniform float uShininess;       // the highlight's exponent: the larger, the smaller it is

in VertexData {
    vec3 position;
    vec3 normal;
    vec2 textureCoord;
} f_in;

out vec3 fb_color;

void main() {
    vec3 ambient = uAmbientStrength * uLightColor;

    // Interpolated unit normals are shorter than 1 between vertices: normalize again.
    vec3 norm = normalize(f_in.normal);
    // MISTAKE (diffuse.two_sided_flip): see mistake.toml
    if (!gl_FrontFacing) norm = -norm;
    // The light travels along uLightDirection; lighting needs the way toward the light.
    vec3 lightDir = normalize(-uLightDirection);
    float diff = max(dot(norm, lightDir), 0.0);
    vec3 diffuse = diff * uLightColor;

    vec3 viewDir = normalize(-f_in.position);
    vec3 reflectDir = reflect(-lightDir, norm);
    // Clamp before pow: pow of a negative base is undefined (NaN in practice).
    float spec = pow(max(dot(viewDir, reflectDir), 0.0), uShininess);
    vec3 specular = uSpecularStrength * spec * uLightColor;

    fb_color = (ambient + diffuse + specular) * uColor;
}
