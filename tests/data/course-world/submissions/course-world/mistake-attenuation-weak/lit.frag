#version 330 core

// Blinn-Phong in world space with a material struct and two lights of the framework's two
// kinds: a point light that fades with distance, and a directional light (the sun).

struct Material {
    vec3 ambient;
    vec3 diffuse;
    vec3 specular;
    float shininess;
};

struct PointLight {
    vec3 position;
    vec3 ambient;
    vec3 diffuse;
    vec3 specular;
    float constant;
    float linear;
    float quadratic;
};

struct DirectionalLight {
    vec3 direction;  // the way the light travels
    vec3 ambient;
    vec3 diffuse;
    vec3 specular;
};

uniform Material material;
uniform PointLight uLamp;
uniform DirectionalLight uSun;
uniform vec3 uEye;  // the camera, in world space

in vec3 vWorldPosition;
in vec3 vWorldNormal;

out vec4 outColour;

// Diffuse and specular of one light, l the unit vector towards it.
vec3 lit(vec3 n, vec3 l, vec3 v, vec3 diffuse, vec3 specular) {
    float nDotL = dot(n, l);
    vec3 colour = material.diffuse * diffuse * max(nDotL, 0.0);
    if (nDotL > 0.0) {
        vec3 h = normalize(l + v);
        colour += material.specular * specular * pow(max(dot(n, h), 0.0), material.shininess);
    }
    return colour;
}

void main() {
    vec3 n = normalize(vWorldNormal);
    vec3 v = normalize(uEye - vWorldPosition);

    vec3 toLamp = uLamp.position - vWorldPosition;
    float d = length(toLamp);
    float attenuation = 1.0 / (uLamp.constant + uLamp.linear * d + uLamp.quadratic * d);  // d, not d * d
    vec3 colour = material.ambient * uLamp.ambient +
                  attenuation * lit(n, toLamp / d, v, uLamp.diffuse, uLamp.specular);

    colour += material.ambient * uSun.ambient + lit(n, normalize(-uSun.direction), v, uSun.diffuse, uSun.specular);

    outColour = vec4(colour, 1.0);
}
