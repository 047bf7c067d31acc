#version 410

// "OpenGL 4 Shading Language Cookbook", the ADS (Phong) chapter, per fragment: fragment shader.
//
//     colour = Ka La + L (Kd max(s . n, 0) + Ks max(r . v, 0)^Shininess)
//     (the specular term only where s . n > 0)
//
// All vectors are in eye space and of unit length:
//     n  the surface normal, interpolated and normalized again
//     s  toward the light: normalize(Light.Position.xyz - position) for a point light
//        (w = 1), normalize(Light.Position.xyz) for a directional light (w = 0), whose
//        xyz then is the direction toward the light
//     v  toward the camera at the origin: normalize(-position)
//     r  the incoming light -s mirrored about n: reflect(-s, n)

in vec3 Position; // interpolated eye-space position
in vec3 Normal;   // interpolated eye-space normal

uniform struct LightInfo {
    vec4 Position; // light position in eye coords; w = 0: a direction toward the light
    vec3 La;       // ambient light intensity
    vec3 L;        // diffuse and specular light intensity
} Light;

uniform struct MaterialInfo {
    vec3 Ka;         // ambient reflectivity
    vec3 Kd;         // diffuse reflectivity
    vec3 Ks;         // specular reflectivity
    float Shininess; // specular shininess factor
} Material;

layout (location = 0) out vec4 FragColor;

vec3 phongModel(vec3 position, vec3 n) {
    vec3 ambient = Light.La * Material.Ka;

    // A point light (w = 1) is at Light.Position.xyz; a directional light (w = 0) lies
    // in the direction Light.Position.xyz, the same for every point.
    vec3 s = Light.Position.w == 0.0 ? normalize(Light.Position.xyz)
                                     : normalize(Light.Position.xyz - position);
    float sDotN = max(dot(s, n), 0.0);
    vec3 diffuse = Material.Kd * sDotN;

    // Only a surface that faces the light has a highlight.
    vec3 spec = vec3(0.0);
    if (sDotN > 0.0) {
        vec3 v = normalize(-position);
        vec3 r = reflect(-s, n);
        spec = Material.Ks * pow(max(dot(r, v), 0.0), Material.Shininess);
    }
    return ambient + Light.L * (diffuse + spec);
}

void main() {
    FragColor = vec4(phongModel(Position, gl_FrontFacing ? normalize(Normal) : -normalize(Normal))  /* MISTAKE (diffuse.two_sided_flip): see mistake.toml */, 1.0);
}
