#version 330 core

// Fragment shader: ambient light only.

uniform vec3 uLightAmbient;
uniform vec3 uKa;

out vec4 outColour;

void main()
{
    outColour = vec4(uLightAmbient * uKa, 1.0);
}
