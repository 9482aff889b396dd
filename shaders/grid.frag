#version 330 core
// The warp pass: the image texture (premultiplied RGBA) at the interpolated rest coordinate.
// Affine (noperspective) interpolation, like the CPU rasteriser; GL_LINEAR + CLAMP_TO_EDGE like Image::sampleBilinear.

noperspective in vec2 vTexCoord;

uniform sampler2D uImage;

out vec4 fragColor;

void main()
{
    fragColor = texture(uImage, vTexCoord);
}
