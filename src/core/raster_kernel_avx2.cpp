// The rasteriser's inner loop built with -mavx2 (src/core/CMakeLists.txt); called only where the CPU has AVX2.
#define SIMPLICIA_SHADE shadeAvx2
#define SIMPLICIA_SHADE_SPAN shadeSpanAvx2
#define SIMPLICIA_COVER_ROW coverRowAvx2
#define SIMPLICIA_SHADE_TRIANGLE shadeTriangleAvx2
#include "core/raster_kernel.inc"
