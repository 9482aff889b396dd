#pragma once
// The one include of the OpenGL API (STYLE.md: "the GPU is behind one door"). Only src/render/*.cpp and the GL
// tests include this; the public headers of simplicia_gl do not. Core profile prototypes only: libOpenGL (GLVND)
// exports every entry point, so no loader is needed.
#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
#include <GL/glcorearb.h>
