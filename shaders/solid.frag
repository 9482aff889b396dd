#version 330 core
// A constant premultiplied colour: the canvas background, drawn under the accumulated layers
// (blending GL_ONE_MINUS_DST_ALPHA, GL_ONE: out = layers + (1 - layers.a) * background).

uniform vec4 uColor;

out vec4 fragColor;

void main()
{
    fragColor = uColor;
}
