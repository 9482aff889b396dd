#version 330 core
// The cross-dissolve: one warped layer (premultiplied RGBA) times its blend weight, added into the canvas
// (blending GL_ONE, GL_ONE). The layer and the canvas have the same size and orientation.

uniform sampler2D uLayer;
uniform float uWeight;

out vec4 fragColor;

void main()
{
    fragColor = uWeight * texelFetch(uLayer, ivec2(gl_FragCoord.xy), 0);
}
