#version 330 core
// The warp pass: one moved grid vertex (ARCHITECTURE.md §1, forward mapping).
// aPosition: canvas pixels (origin top-left, y down). aTexCoord: rest texture coordinate, image px / image size.

layout(location = 0) in vec2 aPosition;
layout(location = 1) in vec2 aTexCoord;

uniform vec2 uCanvasSize; // canvas width, height in pixels

noperspective out vec2 vTexCoord;

void main()
{
    // Canvas y runs down, NDC y runs up: canvas row 0 lands on the framebuffer's top row, so the framebuffer
    // holds the picture the GL way up (row 0 at the bottom) and the one readback flip makes it top-down.
    vec2 ndc = vec2(aPosition.x / uCanvasSize.x * 2.0 - 1.0, 1.0 - aPosition.y / uCanvasSize.y * 2.0);
    gl_Position = vec4(ndc, 0.0, 1.0);
    vTexCoord = aTexCoord;
}
