// The rasteriser's inner loop for the baseline x86-64 (SSE2), and the run-time choice between it and AVX2's.
#define SIMPLICIA_SHADE shadeBaseline
#define SIMPLICIA_SHADE_SPAN shadeSpanBaseline
#define SIMPLICIA_COVER_ROW coverRowBaseline
#define SIMPLICIA_SHADE_TRIANGLE shadeTriangleBaseline
#include "core/raster_kernel.inc"

namespace simplicia::detail {

ShadeFn shadeFunction()
{
    static const ShadeFn fn = __builtin_cpu_supports("avx2") ? shadeAvx2 : shadeBaseline;
    return fn;
}

ShadeSpanFn shadeSpanFunction()
{
    static const ShadeSpanFn fn = __builtin_cpu_supports("avx2") ? shadeSpanAvx2 : shadeSpanBaseline;
    return fn;
}

ShadeTriangleFn shadeTriangleFunction()
{
    static const ShadeTriangleFn fn = __builtin_cpu_supports("avx2") ? shadeTriangleAvx2 : shadeTriangleBaseline;
    return fn;
}

CoverRowFn coverRowFunction()
{
    static const CoverRowFn fn = __builtin_cpu_supports("avx2") ? coverRowAvx2 : coverRowBaseline;
    return fn;
}

} // namespace simplicia::detail
