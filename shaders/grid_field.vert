#version 330 core
// The field evaluated here instead of on the CPU (GlOptions::FieldEval::Shader): one grid vertex at rest on the
// canvas, moved by the blended translation field of docs/math.md. The renderer runs it once per vertex as a
// transform feedback pass (vMoved) and then draws the moved grid with grid.vert, because drawing the triangles
// through it would evaluate a shared vertex once per triangle; gl_Position is set as grid.vert would, so that it
// can also draw directly. The arithmetic is the CPU float fast path's (core/field_cache.cpp: pairBlock, evaluateFieldFast):
// the same local coordinates, distances, kernel formulas and parameter caps (the renderer packs core's
// sourceFrame()), so the two agree to float rounding.
//
// aPosition: rest position carried onto the canvas (placement applied), canvas pixels. aTexCoord: as grid.vert.
// uPairs: 7 RGBA32F texels per pair (GlRenderer packs them, see packFieldPairs):
//   0: s0.x, s0.y, kind (1 point, 2 line, 3 triangle), kernel (0 exp, 1 hermite, 2 beier-neely)
//   1: du.x, du.y, dv.x, dv.y        local coordinates u = r·du, v = r·dv, r = x - s0
//   2: e1.x, e1.y, e2.x, e2.y        source edges from s0 (for distances)
//   3: 1/|e1|^2, 1/|e2|^2, 1/|e2-e1|^2, 1/mu (capped)
//   4: 1-a, a (clamped), b (capped), logConst (clamped)
//   5: t0.x, t0.y, t1.x, t1.y        target frame: x' = t0 + u t1 + v t2 (points: x' = x + t0)
//   6: t2.x, t2.y, 0, 0

layout(location = 0) in vec2 aPosition;
layout(location = 1) in vec2 aTexCoord;

uniform vec2 uCanvasSize;
uniform samplerBuffer uPairs;
uniform int uPairCount;

noperspective out vec2 vTexCoord;
out vec2 vMoved; // the moved canvas position, for transform feedback (the tests compare it with the CPU)

float segmentDistance(vec2 r, vec2 d, float invLen2)
{
    float u = clamp(dot(r, d) * invLen2, 0.0, 1.0);
    return length(r - u * d);
}

void main()
{
    vec2 x = aPosition;
    // Online log-sum-exp: the running maximum log-weight m and the weights scaled by exp(-m), so that far from
    // every feature (all weights underflowing) or with extreme kernels (mu = 1e-3, b = 50) nothing overflows
    // or divides 0 by 0. The sum is at least 1 once a pair is seen.
    float m = -3.0e38;
    float sum = 0.0;
    vec2 acc = vec2(0.0); // sum of w * (x'_k - x): translations, so that x itself is added once, at full precision
    for (int k = 0; k < uPairCount; ++k) {
        int o = 7 * k;
        vec4 p0 = texelFetch(uPairs, o);
        vec4 p1 = texelFetch(uPairs, o + 1);
        vec4 p2 = texelFetch(uPairs, o + 2);
        vec4 p3 = texelFetch(uPairs, o + 3);
        vec4 p4 = texelFetch(uPairs, o + 4);
        vec4 p5 = texelFetch(uPairs, o + 5);
        vec4 p6 = texelFetch(uPairs, o + 6);
        int kind = int(p0.z + 0.5);
        int kernel = int(p0.w + 0.5);
        vec2 r = x - p0.xy;
        float u = dot(r, p1.xy);
        float v = dot(r, p1.zw);
        float d;
        vec2 t;
        if (kind == 1) {
            d = length(r);
            t = p5.xy;
        } else if (kind == 2) {
            d = segmentDistance(r, p2.xy, p3.x);
            t = (p5.xy - x) + u * p5.zw + v * p6.xy;
        } else {
            float d1 = segmentDistance(r, p2.xy, p3.x);
            float d2 = segmentDistance(r, p2.zw, p3.y);
            float d3 = segmentDistance(r - p2.xy, p2.zw - p2.xy, p3.z);
            bool inside = u >= 0.0 && v >= 0.0 && u + v <= 1.0;
            d = inside ? 0.0 : min(min(d1, d2), d3);
            t = (p5.xy - x) + u * p5.zw + v * p6.xy;
        }
        float lw;
        if (kernel == 0) {
            lw = -d * p3.w;
        } else if (kernel == 1) {
            float s = min(d * p3.w, 1.0);
            lw = log(1.0 - p4.x * s * s * (3.0 - 2.0 * s));
        } else {
            lw = p4.w - p4.z * log(p4.y + d);
        }
        if (lw > m) {
            float scale = exp(m - lw); // 0 for the first pair
            sum = sum * scale + 1.0;
            acc = acc * scale + t;
            m = lw;
        } else {
            float w = exp(lw - m);
            sum += w;
            acc += w * t;
        }
    }
    vec2 moved = uPairCount > 0 ? x + acc / sum : x;
    vMoved = moved;
    vec2 ndc = vec2(moved.x / uCanvasSize.x * 2.0 - 1.0, 1.0 - moved.y / uCanvasSize.y * 2.0);
    gl_Position = vec4(ndc, 0.0, 1.0);
    vTexCoord = aTexCoord;
}
