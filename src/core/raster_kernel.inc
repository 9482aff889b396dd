// The rasteriser's inner loops, included by raster_kernel_baseline.cpp and raster_kernel_avx2.cpp (built with
// -mavx2), which define SIMPLICIA_SHADE, SIMPLICIA_SHADE_SPAN and SIMPLICIA_COVER_ROW to the functions' names. Coverage: the edge
// functions at each sample point, in double and in raster.cpp's order of operations (exact, so no sample falls
// through the crack between two triangles). Filtering: The arithmetic is sampleLevel's in float: clamp
// the tap to [0, w - 1] x [0, h - 1] of its level, split it into texel and fraction, interpolate the 2 x 2 texels
// (the padding column and row make clamp-to-edge free). No FMA: the results do not depend on the CPU's extensions
// beyond the order of two interpolations.
#include "core/raster_kernel.h"

#include <immintrin.h>

#include <cstring>

namespace simplicia::detail {

namespace {

// One bilinear tap at (fx, fy), already clamped and in this level's texel units (texel centres at integers).
template <bool kEight>
inline __m128 tap(const SpanLevel& L, int x0, int y0, float tx, float ty)
{
    const std::size_t index = static_cast<std::size_t>(y0) * L.rowStep + static_cast<std::size_t>(x0) * 4;
#if defined(__AVX2__)
    // [t00 | t10] and [t01 | t11] in one register each: interpolate down, then across.
    __m256 r0, r1;
    if constexpr (kEight) {
        const std::uint8_t* p = L.texels8 + index;
        r0 = _mm256_cvtepi32_ps(_mm256_cvtepu8_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p))));
        r1 = _mm256_cvtepi32_ps(_mm256_cvtepu8_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p + L.rowStep))));
    } else {
        const float* p = L.texelsF + index;
        r0 = _mm256_loadu_ps(p);
        r1 = _mm256_loadu_ps(p + L.rowStep);
    }
    const __m256 c = _mm256_add_ps(r0, _mm256_mul_ps(_mm256_sub_ps(r1, r0), _mm256_set1_ps(ty)));
    const __m128 left = _mm256_castps256_ps128(c);
    const __m128 right = _mm256_extractf128_ps(c, 1);
    return _mm_add_ps(left, _mm_mul_ps(_mm_sub_ps(right, left), _mm_set1_ps(tx)));
#else
    __m128 t00, t10, t01, t11;
    if constexpr (kEight) {
        const std::uint8_t* p = L.texels8 + index;
        const __m128i zero = _mm_setzero_si128();
        const __m128i a = _mm_unpacklo_epi8(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p)), zero);
        const __m128i b = _mm_unpacklo_epi8(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p + L.rowStep)), zero);
        t00 = _mm_cvtepi32_ps(_mm_unpacklo_epi16(a, zero));
        t10 = _mm_cvtepi32_ps(_mm_unpackhi_epi16(a, zero));
        t01 = _mm_cvtepi32_ps(_mm_unpacklo_epi16(b, zero));
        t11 = _mm_cvtepi32_ps(_mm_unpackhi_epi16(b, zero));
    } else {
        const float* p = L.texelsF + index;
        t00 = _mm_loadu_ps(p);
        t10 = _mm_loadu_ps(p + 4);
        t01 = _mm_loadu_ps(p + L.rowStep);
        t11 = _mm_loadu_ps(p + L.rowStep + 4);
    }
    const __m128 vy = _mm_set1_ps(ty);
    const __m128 left = _mm_add_ps(t00, _mm_mul_ps(_mm_sub_ps(t01, t00), vy));
    const __m128 right = _mm_add_ps(t10, _mm_mul_ps(_mm_sub_ps(t11, t10), vy));
    return _mm_add_ps(left, _mm_mul_ps(_mm_sub_ps(right, left), _mm_set1_ps(tx)));
#endif
}

// The sum of the sampler's taps around (u, v) on one level.
template <bool kEight>
inline __m128 level(const SpanSampler& s, const SpanLevel& L, float u, float v)
{
    __m128 sum = _mm_setzero_ps();
    const __m128 vu = _mm_set1_ps(u), vv = _mm_set1_ps(v);
    const __m128 sx = _mm_set1_ps(L.scaleX), sy = _mm_set1_ps(L.scaleY), half = _mm_set1_ps(0.5f);
    const __m128 maxX = _mm_set1_ps(L.maxX), maxY = _mm_set1_ps(L.maxY), zero = _mm_setzero_ps();
    alignas(16) int xi[4], yi[4];
    alignas(16) float txs[4], tys[4];
    for (int k = 0; k < s.taps; k += 4) {
        // Four taps' coordinates at once: clamp (max first, so that NaN goes to 0), split.
        __m128 fx = _mm_sub_ps(_mm_mul_ps(_mm_add_ps(vu, _mm_load_ps(s.ox + k)), sx), half);
        __m128 fy = _mm_sub_ps(_mm_mul_ps(_mm_add_ps(vv, _mm_load_ps(s.oy + k)), sy), half);
        fx = _mm_min_ps(_mm_max_ps(fx, zero), maxX);
        fy = _mm_min_ps(_mm_max_ps(fy, zero), maxY);
        const __m128i ix = _mm_cvttps_epi32(fx), iy = _mm_cvttps_epi32(fy);
        _mm_store_si128(reinterpret_cast<__m128i*>(xi), ix);
        _mm_store_si128(reinterpret_cast<__m128i*>(yi), iy);
        _mm_store_ps(txs, _mm_sub_ps(fx, _mm_cvtepi32_ps(ix)));
        _mm_store_ps(tys, _mm_sub_ps(fy, _mm_cvtepi32_ps(iy)));
        const int count = s.taps - k < 4 ? s.taps - k : 4;
        for (int j = 0; j < count; ++j) {
            sum = _mm_add_ps(sum, tap<kEight>(L, xi[j], yi[j], txs[j], tys[j]));
        }
    }
    return sum;
}

#if defined(__AVX2__)
// 8-bit texels in fixed point (the AVX2 build has SSSE3's byte multiply-add): each tap's fractions become weights
// out of 127 across (bytes) and 2048 down (16-bit words), the texels are multiplied and summed in integers (16
// taps of 255 * 127 * 2048 stay below 2^31), and the level's sum comes back as a float scaled by 1 / (127 * 2048).
// So a tap moves by at most 1/254 texel across (GPUs use 1/256) and 1/4096 down.
inline __m128i tap8(const std::uint8_t* p, std::size_t rowStep, __m128i wx, __m128i wy)
{
    const __m128i r0 = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(p));           // t00 t10
    const __m128i r1 = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(p + rowStep)); // t01 t11
    // Channels side by side: r00 r10 g00 g10 b00 b10 a00 a10 | r01 r11 ...; then across (x 127).
    const __m128i across =
        _mm_maddubs_epi16(_mm_shuffle_epi8(_mm_unpacklo_epi64(r0, r1),
                                           _mm_setr_epi8(0, 4, 1, 5, 2, 6, 3, 7, 8, 12, 9, 13, 10, 14, 11, 15)),
                          wx);
    // Top and bottom of each channel side by side, then down (x 2048).
    const __m128i pairs = _mm_shuffle_epi8(across, _mm_setr_epi8(0, 1, 8, 9, 2, 3, 10, 11, 4, 5, 12, 13, 6, 7, 14, 15));
    return _mm_madd_epi16(pairs, wy);
}

// Two taps at once, one in each 128-bit lane, with tap8's arithmetic lane for lane (integer sums: the same result in
// any order). wx and wy hold each lane's tap's weights as tap8 takes them.
inline __m256i tap8Pair(const std::uint8_t* p, const std::uint8_t* q, std::size_t rowStep, __m256i wx, __m256i wy)
{
    const __m128i a = _mm_unpacklo_epi64(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p)),
                                         _mm_loadl_epi64(reinterpret_cast<const __m128i*>(p + rowStep)));
    const __m128i b = _mm_unpacklo_epi64(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(q)),
                                         _mm_loadl_epi64(reinterpret_cast<const __m128i*>(q + rowStep)));
    const __m256i r = _mm256_inserti128_si256(_mm256_castsi128_si256(a), b, 1);
    const __m256i across =
        _mm256_maddubs_epi16(_mm256_shuffle_epi8(r, _mm256_setr_epi8(0, 4, 1, 5, 2, 6, 3, 7, 8, 12, 9, 13, 10, 14, 11,
                                                                     15, 0, 4, 1, 5, 2, 6, 3, 7, 8, 12, 9, 13, 10, 14,
                                                                     11, 15)),
                             wx);
    const __m256i pairs =
        _mm256_shuffle_epi8(across, _mm256_setr_epi8(0, 1, 8, 9, 2, 3, 10, 11, 4, 5, 12, 13, 6, 7, 14, 15, 0, 1, 8, 9,
                                                     2, 3, 10, 11, 4, 5, 12, 13, 6, 7, 14, 15));
    return _mm256_madd_epi16(pairs, wy);
}

inline __m128 level8(const SpanSampler& s, const SpanLevel& L, float u, float v)
{
    __m128i sum = _mm_setzero_si128();
    __m256i sum2 = _mm256_setzero_si256();
    const __m128 vu = _mm_set1_ps(u), vv = _mm_set1_ps(v);
    const __m128 sx = _mm_set1_ps(L.scaleX), sy = _mm_set1_ps(L.scaleY), half = _mm_set1_ps(0.5f);
    const __m128 maxX = _mm_set1_ps(L.maxX), maxY = _mm_set1_ps(L.maxY), zero = _mm_setzero_ps();
    const __m128 k127 = _mm_set1_ps(127.0f), k2048 = _mm_set1_ps(2048.0f);
    const __m128i row = _mm_set1_epi32(static_cast<int>(L.rowStep));
    const __m128i w127 = _mm_set1_epi32(127), w2048 = _mm_set1_epi32(2048);
    const __m256i first = _mm256_setr_epi32(0, 0, 0, 0, 1, 1, 1, 1), second = _mm256_setr_epi32(2, 2, 2, 2, 3, 3, 3, 3);
    alignas(16) std::uint32_t index[4];
    for (int k = 0; k < s.taps; k += 4) {
        __m128 fx = _mm_sub_ps(_mm_mul_ps(_mm_add_ps(vu, _mm_load_ps(s.ox + k)), sx), half);
        __m128 fy = _mm_sub_ps(_mm_mul_ps(_mm_add_ps(vv, _mm_load_ps(s.oy + k)), sy), half);
        fx = _mm_min_ps(_mm_max_ps(fx, zero), maxX);
        fy = _mm_min_ps(_mm_max_ps(fy, zero), maxY);
        const __m128i ix = _mm_cvttps_epi32(fx), iy = _mm_cvttps_epi32(fy);
        const __m128i tx = _mm_cvtps_epi32(_mm_mul_ps(_mm_sub_ps(fx, _mm_cvtepi32_ps(ix)), k127));
        const __m128i ty = _mm_cvtps_epi32(_mm_mul_ps(_mm_sub_ps(fy, _mm_cvtepi32_ps(iy)), k2048));
        _mm_store_si128(reinterpret_cast<__m128i*>(index),
                        _mm_add_epi32(_mm_mullo_epi32(iy, row), _mm_slli_epi32(ix, 2)));
        // (127 - t, t) as two bytes across, twice in each 32-bit lane; (2048 - t, t) as two 16-bit words down.
        const __m128i across = _mm_or_si128(_mm_slli_epi32(tx, 8), _mm_sub_epi32(w127, tx));
        const __m128i wx = _mm_or_si128(across, _mm_slli_epi32(across, 16));
        const __m128i wy = _mm_or_si128(_mm_slli_epi32(ty, 16), _mm_sub_epi32(w2048, ty));
        const __m256i wx256 = _mm256_castsi128_si256(wx), wy256 = _mm256_castsi128_si256(wy);
        const int count = s.taps - k < 4 ? s.taps - k : 4;
        if (count >= 2) {
            sum2 = _mm256_add_epi32(sum2, tap8Pair(L.texels8 + index[0], L.texels8 + index[1], L.rowStep,
                                                   _mm256_permutevar8x32_epi32(wx256, first),
                                                   _mm256_permutevar8x32_epi32(wy256, first)));
        }
        if (count == 4) {
            sum2 = _mm256_add_epi32(sum2, tap8Pair(L.texels8 + index[2], L.texels8 + index[3], L.rowStep,
                                                   _mm256_permutevar8x32_epi32(wx256, second),
                                                   _mm256_permutevar8x32_epi32(wy256, second)));
        } else if (count == 3) {
            sum = _mm_add_epi32(sum, tap8(L.texels8 + index[2], L.rowStep, _mm_shuffle_epi32(wx, 0xAA),
                                          _mm_shuffle_epi32(wy, 0xAA)));
        } else if (count == 1) {
            sum = _mm_add_epi32(sum, tap8(L.texels8 + index[0], L.rowStep, _mm_shuffle_epi32(wx, 0x00),
                                          _mm_shuffle_epi32(wy, 0x00)));
        }
    }
    sum = _mm_add_epi32(sum, _mm_add_epi32(_mm256_castsi256_si128(sum2), _mm256_extracti128_si256(sum2, 1)));
    return _mm_mul_ps(_mm_cvtepi32_ps(sum), _mm_set1_ps(1.0f / (127.0f * 2048.0f)));
}
#endif

template <bool kEight>
inline __m128 levelSum(const SpanSampler& s, const SpanLevel& L, float u, float v)
{
#if defined(__AVX2__)
    if constexpr (kEight) {
        return level8(s, L, u, v);
    }
#endif
    return level<kEight>(s, L, u, v);
}

template <bool kEight>
void shade(const SpanSampler& s, const float* u, const float* v, int n, float* out)
{
    const __m128 w0 = _mm_set1_ps(s.weight[0]);
    if (s.levels == 1) {
        for (int i = 0; i < n; ++i) {
            _mm_storeu_ps(out + 4 * i, _mm_mul_ps(levelSum<kEight>(s, s.level[0], u[i], v[i]), w0));
        }
        return;
    }
    const __m128 w1 = _mm_set1_ps(s.weight[1]);
    for (int i = 0; i < n; ++i) {
        const __m128 a = _mm_mul_ps(levelSum<kEight>(s, s.level[0], u[i], v[i]), w0);
        const __m128 b = _mm_mul_ps(levelSum<kEight>(s, s.level[1], u[i], v[i]), w1);
        _mm_storeu_ps(out + 4 * i, _mm_add_ps(a, b));
    }
}

#if defined(__AVX2__)
// The one-tap plan (a region the warp does not minify) on 8-bit texels, four pixels at a time: the lanes that
// level8 gives to a pixel's taps hold four pixels' single taps instead, with level8's arithmetic lane for lane, so
// each pixel comes out exactly as the general loop makes it. Its constants are made once (a triangle's rows share
// them).
struct OneTap8 {
    const SpanLevel& L;
    __m128 sx, sy, maxX, maxY, ox, oy, w0, bg;
    __m128i row;
    bool over;
    explicit OneTap8(const SpanSampler& s)
        : L(s.level[0])
        , sx(_mm_set1_ps(L.scaleX))
        , sy(_mm_set1_ps(L.scaleY))
        , maxX(_mm_set1_ps(L.maxX))
        , maxY(_mm_set1_ps(L.maxY))
        , ox(_mm_set1_ps(s.ox[0]))
        , oy(_mm_set1_ps(s.oy[0]))
        , w0(_mm_set1_ps(s.weight[0]))
        , bg(_mm_load_ps(s.background))
        , row(_mm_set1_epi32(static_cast<int>(L.rowStep)))
        , over(s.over)
    {}

    // Two pixels' colours (one in each 128-bit lane) from their summed taps: level8's scaling, then the weight and
    // the composite, lane for lane.
    __m256 colours(__m256i sum) const
    {
        const __m256 unit = _mm256_set1_ps(1.0f / (127.0f * 2048.0f));
        __m256 c = _mm256_mul_ps(_mm256_mul_ps(_mm256_cvtepi32_ps(sum), unit), _mm256_set_m128(w0, w0));
        if (over) {
            const __m256 b = _mm256_set_m128(bg, bg);
            c = _mm256_add_ps(c, _mm256_mul_ps(_mm256_sub_ps(_mm256_set1_ps(1.0f),
                                                             _mm256_shuffle_ps(c, c, _MM_SHUFFLE(3, 3, 3, 3))),
                                               b));
        }
        return c;
    }

    void operator()(double u0, double v0, double du, double dv, int n, float* out) const
    {
        const __m128 half = _mm_set1_ps(0.5f), zero = _mm_setzero_ps(), one = _mm_set1_ps(1.0f);
        const __m128 k127 = _mm_set1_ps(127.0f), k2048 = _mm_set1_ps(2048.0f);
        const __m128i w127 = _mm_set1_epi32(127), w2048 = _mm_set1_epi32(2048);
        const __m128 unit = _mm_set1_ps(1.0f / (127.0f * 2048.0f));
        const __m256i first = _mm256_setr_epi32(0, 0, 0, 0, 1, 1, 1, 1);
        const __m256i second = _mm256_setr_epi32(2, 2, 2, 2, 3, 3, 3, 3);
        // u0 + i du in double, then rounded to float, four pixels at once: the scalar expression's operations.
        const __m256d lanes = _mm256_setr_pd(0.0, 1.0, 2.0, 3.0);
        const __m256d vu0 = _mm256_set1_pd(u0), vv0 = _mm256_set1_pd(v0);
        const __m256d vdu = _mm256_set1_pd(du), vdv = _mm256_set1_pd(dv);
        const std::uint8_t* t = L.texels8;
        for (int i = 0; i < n; i += 4) {
            // A last group of fewer than 4 pixels computes its coordinates in all four lanes (those beyond the run
            // are clamped into the texture like any tap) and takes and stores the taps of its own pixels only.
            const int count = n - i < 4 ? n - i : 4;
            const __m256d k = _mm256_add_pd(_mm256_set1_pd(static_cast<double>(i)), lanes); // exact
            const __m128 vu = _mm256_cvtpd_ps(_mm256_add_pd(vu0, _mm256_mul_pd(k, vdu)));
            const __m128 vv = _mm256_cvtpd_ps(_mm256_add_pd(vv0, _mm256_mul_pd(k, vdv)));
            __m128 fx = _mm_sub_ps(_mm_mul_ps(_mm_add_ps(vu, ox), sx), half);
            __m128 fy = _mm_sub_ps(_mm_mul_ps(_mm_add_ps(vv, oy), sy), half);
            fx = _mm_min_ps(_mm_max_ps(fx, zero), maxX);
            fy = _mm_min_ps(_mm_max_ps(fy, zero), maxY);
            const __m128i ix = _mm_cvttps_epi32(fx), iy = _mm_cvttps_epi32(fy);
            const __m128i tx = _mm_cvtps_epi32(_mm_mul_ps(_mm_sub_ps(fx, _mm_cvtepi32_ps(ix)), k127));
            const __m128i ty = _mm_cvtps_epi32(_mm_mul_ps(_mm_sub_ps(fy, _mm_cvtepi32_ps(iy)), k2048));
            const __m128i index = _mm_add_epi32(_mm_mullo_epi32(iy, row), _mm_slli_epi32(ix, 2));
            // (127 - t, t) as two bytes across, twice in each 32-bit lane; (2048 - t, t) as two 16-bit words down.
            const __m128i across = _mm_or_si128(_mm_slli_epi32(tx, 8), _mm_sub_epi32(w127, tx));
            const __m128i wx128 = _mm_or_si128(across, _mm_slli_epi32(across, 16));
            const __m128i wy128 = _mm_or_si128(_mm_slli_epi32(ty, 16), _mm_sub_epi32(w2048, ty));
            const __m256i wx = _mm256_castsi128_si256(wx128), wy = _mm256_castsi128_si256(wy128);
            if (count >= 2) { // pixels i and i + 1, one in each lane
                const __m256i sum =
                    tap8Pair(t + static_cast<std::uint32_t>(_mm_cvtsi128_si32(index)),
                             t + static_cast<std::uint32_t>(_mm_extract_epi32(index, 1)), L.rowStep,
                             _mm256_permutevar8x32_epi32(wx, first), _mm256_permutevar8x32_epi32(wy, first));
                _mm256_storeu_ps(out + 4 * i, colours(sum));
            }
            if (count == 4) {
                const __m256i sum =
                    tap8Pair(t + static_cast<std::uint32_t>(_mm_extract_epi32(index, 2)),
                             t + static_cast<std::uint32_t>(_mm_extract_epi32(index, 3)), L.rowStep,
                             _mm256_permutevar8x32_epi32(wx, second), _mm256_permutevar8x32_epi32(wy, second));
                _mm256_storeu_ps(out + 4 * (i + 2), colours(sum));
            } else if (count == 3 || count == 1) { // the odd last pixel alone
                const int j = count - 1;
                const std::uint32_t at =
                    static_cast<std::uint32_t>(j == 0 ? _mm_cvtsi128_si32(index) : _mm_extract_epi32(index, 2));
                const __m128i sum =
                    tap8(t + at, L.rowStep, j == 0 ? _mm_shuffle_epi32(wx128, 0x00) : _mm_shuffle_epi32(wx128, 0xAA),
                         j == 0 ? _mm_shuffle_epi32(wy128, 0x00) : _mm_shuffle_epi32(wy128, 0xAA));
                __m128 c = _mm_mul_ps(_mm_mul_ps(_mm_cvtepi32_ps(sum), unit), w0);
                if (over) {
                    c = _mm_add_ps(c, _mm_mul_ps(_mm_sub_ps(one, _mm_shuffle_ps(c, c, _MM_SHUFFLE(3, 3, 3, 3))), bg));
                }
                _mm_storeu_ps(out + 4 * (i + j), c);
            }
        }
    }
};

// A level's constants for the four-tap loop.
struct FourTapLevel {
    __m128 sx, sy, maxX, maxY;
    __m128i row;
    const std::uint8_t* texels;
    std::size_t rowStep;
    explicit FourTapLevel(const SpanLevel& L)
        : sx(_mm_set1_ps(L.scaleX))
        , sy(_mm_set1_ps(L.scaleY))
        , maxX(_mm_set1_ps(L.maxX))
        , maxY(_mm_set1_ps(L.maxY))
        , row(_mm_set1_epi32(static_cast<int>(L.rowStep)))
        , texels(L.texels8)
        , rowStep(L.rowStep)
    {}
};

// level8 of a plan of kTaps taps (2 x 2 is the usual where the warp turns or shrinks the image, 2 x 1 and 3 x 2
// where it turns and stretches), unrolled with its constants hoisted: the same taps with the same weights, summed in
// integers, so the same sum in any order. Each group of four taps' coordinates is split in one go, as level8 does.
template <int kTaps>
inline __m128 taps8(const FourTapLevel& L, const __m128* ox, const __m128* oy, float u, float v)
{
    const __m128 half = _mm_set1_ps(0.5f), zero = _mm_setzero_ps();
    const __m128 k127 = _mm_set1_ps(127.0f), k2048 = _mm_set1_ps(2048.0f);
    const __m128i w127 = _mm_set1_epi32(127), w2048 = _mm_set1_epi32(2048);
    const __m256i first = _mm256_setr_epi32(0, 0, 0, 0, 1, 1, 1, 1), second = _mm256_setr_epi32(2, 2, 2, 2, 3, 3, 3, 3);
    const __m128 vu = _mm_set1_ps(u), vv = _mm_set1_ps(v);
    const std::uint8_t* t = L.texels;
    __m256i sum2 = _mm256_setzero_si256();
    __m128i sum = _mm_setzero_si128();
    for (int g = 0; g < (kTaps + 3) / 4; ++g) {
        const int count = kTaps - 4 * g < 4 ? kTaps - 4 * g : 4;
        __m128 fx = _mm_sub_ps(_mm_mul_ps(_mm_add_ps(vu, ox[g]), L.sx), half);
        __m128 fy = _mm_sub_ps(_mm_mul_ps(_mm_add_ps(vv, oy[g]), L.sy), half);
        fx = _mm_min_ps(_mm_max_ps(fx, zero), L.maxX);
        fy = _mm_min_ps(_mm_max_ps(fy, zero), L.maxY);
        const __m128i ix = _mm_cvttps_epi32(fx), iy = _mm_cvttps_epi32(fy);
        const __m128i tx = _mm_cvtps_epi32(_mm_mul_ps(_mm_sub_ps(fx, _mm_cvtepi32_ps(ix)), k127));
        const __m128i ty = _mm_cvtps_epi32(_mm_mul_ps(_mm_sub_ps(fy, _mm_cvtepi32_ps(iy)), k2048));
        const __m128i index = _mm_add_epi32(_mm_mullo_epi32(iy, L.row), _mm_slli_epi32(ix, 2));
        const __m128i across = _mm_or_si128(_mm_slli_epi32(tx, 8), _mm_sub_epi32(w127, tx));
        const __m128i wx128 = _mm_or_si128(across, _mm_slli_epi32(across, 16));
        const __m128i wy128 = _mm_or_si128(_mm_slli_epi32(ty, 16), _mm_sub_epi32(w2048, ty));
        const __m256i wx = _mm256_castsi128_si256(wx128), wy = _mm256_castsi128_si256(wy128);
        if (count >= 2) {
            sum2 = _mm256_add_epi32(sum2, tap8Pair(t + static_cast<std::uint32_t>(_mm_cvtsi128_si32(index)),
                                                   t + static_cast<std::uint32_t>(_mm_extract_epi32(index, 1)),
                                                   L.rowStep, _mm256_permutevar8x32_epi32(wx, first),
                                                   _mm256_permutevar8x32_epi32(wy, first)));
        }
        if (count == 4) {
            sum2 = _mm256_add_epi32(sum2, tap8Pair(t + static_cast<std::uint32_t>(_mm_extract_epi32(index, 2)),
                                                   t + static_cast<std::uint32_t>(_mm_extract_epi32(index, 3)),
                                                   L.rowStep, _mm256_permutevar8x32_epi32(wx, second),
                                                   _mm256_permutevar8x32_epi32(wy, second)));
        } else if (count == 3) {
            sum = _mm_add_epi32(sum, tap8(t + static_cast<std::uint32_t>(_mm_extract_epi32(index, 2)), L.rowStep,
                                          _mm_shuffle_epi32(wx128, 0xAA), _mm_shuffle_epi32(wy128, 0xAA)));
        } else if (count == 1) {
            sum = _mm_add_epi32(sum, tap8(t + static_cast<std::uint32_t>(_mm_cvtsi128_si32(index)), L.rowStep,
                                          _mm_shuffle_epi32(wx128, 0x00), _mm_shuffle_epi32(wy128, 0x00)));
        }
    }
    sum = _mm_add_epi32(sum, _mm_add_epi32(_mm256_castsi256_si128(sum2), _mm256_extracti128_si256(sum2, 1)));
    return _mm_mul_ps(_mm_cvtepi32_ps(sum), _mm_set1_ps(1.0f / (127.0f * 2048.0f)));
}

// shadeRun's loop for a plan of kTaps taps on 8-bit texels (one level or two), its constants made once.
template <int kTaps>
struct Taps8 {
    static constexpr int kGroups = (kTaps + 3) / 4;
    FourTapLevel l0, l1;
    __m128 ox[kGroups], oy[kGroups];
    __m128 w0, w1, bg;
    bool two, over;
    explicit Taps8(const SpanSampler& s)
        : l0(s.level[0])
        , l1(s.level[s.levels == 2 ? 1 : 0])
        , w0(_mm_set1_ps(s.weight[0]))
        , w1(_mm_set1_ps(s.weight[1]))
        , bg(_mm_load_ps(s.background))
        , two(s.levels == 2)
        , over(s.over)
    {
        for (int g = 0; g < kGroups; ++g) {
            ox[g] = _mm_load_ps(s.ox + 4 * g);
            oy[g] = _mm_load_ps(s.oy + 4 * g);
        }
    }

    void operator()(double u0, double v0, double du, double dv, int n, float* out) const
    {
        const __m128 one = _mm_set1_ps(1.0f);
        for (int i = 0; i < n; ++i) {
            const float u = static_cast<float>(u0 + i * du), v = static_cast<float>(v0 + i * dv);
            __m128 c = _mm_mul_ps(taps8<kTaps>(l0, ox, oy, u, v), w0);
            if (two) {
                c = _mm_add_ps(c, _mm_mul_ps(taps8<kTaps>(l1, ox, oy, u, v), w1));
            }
            if (over) {
                c = _mm_add_ps(c, _mm_mul_ps(_mm_sub_ps(one, _mm_shuffle_ps(c, c, _MM_SHUFFLE(3, 3, 3, 3))), bg));
            }
            _mm_storeu_ps(out + 4 * i, c);
        }
    }
};

// Calls f with the runner for the sampler's plan on 8-bit texels and returns true: OneTap8 for one tap of one level,
// Taps8 for the others planFootprint makes (nx x ny taps, up to 4 along the longer axis and 2 along
// the shorter, whose cell is at least half its length). False for any other count: the general loop takes it.
template <typename F>
inline bool withPlan8(const SpanSampler& s, const F& f)
{
    switch (s.taps) {
    case 1:
        if (s.levels == 1) {
            f(OneTap8{s});
        } else {
            f(Taps8<1>{s});
        }
        return true;
    case 2:
        f(Taps8<2>{s});
        return true;
    case 3:
        f(Taps8<3>{s});
        return true;
    case 4:
        f(Taps8<4>{s});
        return true;
    case 6:
        f(Taps8<6>{s});
        return true;
    case 8:
        f(Taps8<8>{s});
        return true;
    default:
        return false;
    }
}
#endif

template <bool kEight>
void shadeRun(const SpanSampler& s, double u0, double v0, double du, double dv, int n, float* out)
{
    const __m128 w0 = _mm_set1_ps(s.weight[0]), w1 = _mm_set1_ps(s.weight[1]);
    const __m128 bg = _mm_load_ps(s.background), one = _mm_set1_ps(1.0f);
    int i = 0;
#if defined(__AVX2__)
    if constexpr (kEight) {
        if (withPlan8(s, [&](const auto& run) { run(u0, v0, du, dv, n, out); })) {
            return;
        }
    }
#endif
    for (; i < n; ++i) {
        const float u = static_cast<float>(u0 + i * du), v = static_cast<float>(v0 + i * dv);
        __m128 c = _mm_mul_ps(levelSum<kEight>(s, s.level[0], u, v), w0);
        if (s.levels == 2) {
            c = _mm_add_ps(c, _mm_mul_ps(levelSum<kEight>(s, s.level[1], u, v), w1));
        }
        if (s.over) {
            c = _mm_add_ps(c, _mm_mul_ps(_mm_sub_ps(one, _mm_shuffle_ps(c, c, _MM_SHUFFLE(3, 3, 3, 3))), bg));
        }
        _mm_storeu_ps(out + 4 * i, c);
    }
}

// shadeRun for any other plan, a row at a time.
template <bool kEight>
struct AnyPlan {
    const SpanSampler& s;
    void operator()(double u0, double v0, double du, double dv, int n, float* out) const
    {
        shadeRun<kEight>(s, u0, v0, du, dv, n, out);
    }
};

// The rows of a narrow triangle (TriangleRows), each row's run of pixels shaded by `run`. A row's pixel centres are
// tested against the three edges with rowRun's arithmetic, four (two without AVX2) at a time, into a mask whose
// lowest and highest bits bound the run.
template <typename Run>
void triangleRows(const Run& run, const TriangleRows& t, int bandY0, int width, float* band, std::uint8_t* mask,
                  std::uint8_t full)
{
    const int boxWidth = t.x1 - t.x0 + 1;
    const std::uint32_t keep =
        static_cast<std::uint32_t>((std::uint64_t{1} << boxWidth) - 1); // a lane past the box does not count
#if defined(__AVX2__)
    const __m256d a0 = _mm256_set1_pd(t.a[0]), a1 = _mm256_set1_pd(t.a[1]), a2 = _mm256_set1_pd(t.a[2]);
    const __m256d k0 = _mm256_set1_pd(t.c[0]), k1 = _mm256_set1_pd(t.c[1]), k2 = _mm256_set1_pd(t.c[2]);
    const __m256d zero = _mm256_setzero_pd(), step = _mm256_set1_pd(4.0);
    const __m256d first = _mm256_setr_pd(t.x0 + 0.5, t.x0 + 1.5, t.x0 + 2.5, t.x0 + 3.5); // exact: small halves
#else
    const __m128d a0 = _mm_set1_pd(t.a[0]), a1 = _mm_set1_pd(t.a[1]), a2 = _mm_set1_pd(t.a[2]);
    const __m128d k0 = _mm_set1_pd(t.c[0]), k1 = _mm_set1_pd(t.c[1]), k2 = _mm_set1_pd(t.c[2]);
    const __m128d zero = _mm_setzero_pd(), step = _mm_set1_pd(2.0);
    const __m128d first = _mm_setr_pd(t.x0 + 0.5, t.x0 + 1.5);
#endif
    for (int y = t.y0; y <= t.y1; ++y) {
        const double py = y + 0.5;
        std::uint64_t wide = 0;
#if defined(__AVX2__)
        const __m256d b0 = _mm256_set1_pd(t.b[0] * py), b1 = _mm256_set1_pd(t.b[1] * py),
                      b2 = _mm256_set1_pd(t.b[2] * py);
        __m256d px = first;
        for (int i = 0; i < boxWidth; i += 4) {
            __m256d in = _mm256_cmp_pd(_mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(a0, px), b0), k0), zero, _CMP_GE_OQ);
            in = _mm256_and_pd(in, _mm256_cmp_pd(_mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(a1, px), b1), k1), zero,
                                                 _CMP_GE_OQ));
            in = _mm256_and_pd(in, _mm256_cmp_pd(_mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(a2, px), b2), k2), zero,
                                                 _CMP_GE_OQ));
            wide |= static_cast<std::uint64_t>(_mm256_movemask_pd(in)) << i;
            px = _mm256_add_pd(px, step);
        }
#else
        const __m128d b0 = _mm_set1_pd(t.b[0] * py), b1 = _mm_set1_pd(t.b[1] * py), b2 = _mm_set1_pd(t.b[2] * py);
        __m128d px = first;
        for (int i = 0; i < boxWidth; i += 2) {
            __m128d in = _mm_cmpge_pd(_mm_add_pd(_mm_add_pd(_mm_mul_pd(a0, px), b0), k0), zero);
            in = _mm_and_pd(in, _mm_cmpge_pd(_mm_add_pd(_mm_add_pd(_mm_mul_pd(a1, px), b1), k1), zero));
            in = _mm_and_pd(in, _mm_cmpge_pd(_mm_add_pd(_mm_add_pd(_mm_mul_pd(a2, px), b2), k2), zero));
            wide |= static_cast<std::uint64_t>(_mm_movemask_pd(in)) << i;
            px = _mm_add_pd(px, step);
        }
#endif
        const std::uint32_t bits = static_cast<std::uint32_t>(wide) & keep;
        if (bits == 0) {
            continue;
        }
        const int lo = t.x0 + __builtin_ctz(bits), hi = t.x0 + 31 - __builtin_clz(bits);
        // (g0 + gy py) + gx px, as raster.cpp's start of a run.
        const double px0 = lo + 0.5;
        const double u0 = (t.g0x + t.gyx * py) + t.gxx * px0, v0 = (t.g0y + t.gyy * py) + t.gxy * px0;
        const std::size_t at =
            static_cast<std::size_t>(y - bandY0) * static_cast<std::size_t>(width) + static_cast<std::size_t>(lo);
        run(u0, v0, t.gxx, t.gxy, hi - lo + 1, band + at * 4);
        std::memset(mask + at, full, static_cast<std::size_t>(hi - lo + 1));
    }
}

} // namespace

void SIMPLICIA_SHADE_SPAN(const SpanSampler& s, double u0, double v0, double du, double dv, int n, float* out)
{
    if (s.level[0].texels8 != nullptr) {
        shadeRun<true>(s, u0, v0, du, dv, n, out);
    } else {
        shadeRun<false>(s, u0, v0, du, dv, n, out);
    }
}

void SIMPLICIA_SHADE_TRIANGLE(const SpanSampler& s, const TriangleRows& t, int bandY0, int width, float* band,
                              std::uint8_t* mask, std::uint8_t full)
{
    if (s.level[0].texels8 != nullptr) {
#if defined(__AVX2__)
        if (withPlan8(s, [&](const auto& run) { triangleRows(run, t, bandY0, width, band, mask, full); })) {
            return;
        }
#endif
        triangleRows(AnyPlan<true>{s}, t, bandY0, width, band, mask, full);
    } else {
        triangleRows(AnyPlan<false>{s}, t, bandY0, width, band, mask, full);
    }
}

void SIMPLICIA_COVER_ROW(const TriangleEdges& e, const double* sampleX, const double* sampleY, int samples, int y,
                         int x0, int x1, std::uint8_t* masks)
{
    int from = x0; // the pixels the vector loops have not done
#if defined(__AVX2__)
    if (samples == 4) {
        const __m256d centre = _mm256_set1_pd(0.5);
        const __m256d sx = _mm256_loadu_pd(sampleX), sy = _mm256_loadu_pd(sampleY);
        const __m256d row = _mm256_set1_pd(static_cast<double>(y));
        __m256d ox[3], by[3], a[3], c[3];
        for (int j = 0; j < 3; ++j) {
            ox[j] = e.perSample[j] ? sx : centre;
            by[j] = _mm256_mul_pd(_mm256_set1_pd(e.b[j]), _mm256_add_pd(row, e.perSample[j] ? sy : centre));
            a[j] = _mm256_set1_pd(e.a[j]);
            c[j] = _mm256_set1_pd(e.c[j]);
        }
        const __m256d zero = _mm256_setzero_pd();
        for (int x = x0; x <= x1; ++x) {
            const __m256d px = _mm256_set1_pd(static_cast<double>(x));
            __m256d m =
                _mm256_cmp_pd(_mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(a[0], _mm256_add_pd(px, ox[0])), by[0]), c[0]),
                              zero, _CMP_GE_OQ);
            m = _mm256_and_pd(
                m,
                _mm256_cmp_pd(_mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(a[1], _mm256_add_pd(px, ox[1])), by[1]), c[1]),
                              zero, _CMP_GE_OQ));
            m = _mm256_and_pd(
                m,
                _mm256_cmp_pd(_mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(a[2], _mm256_add_pd(px, ox[2])), by[2]), c[2]),
                              zero, _CMP_GE_OQ));
            masks[x - x0] = static_cast<std::uint8_t>(_mm256_movemask_pd(m));
        }
        return;
    }
    if (samples == 1) { // the centre of four pixels at a time
        const double py = static_cast<double>(y) + sampleY[0];
        const __m256d by0 = _mm256_set1_pd(e.b[0] * py), by1 = _mm256_set1_pd(e.b[1] * py),
                      by2 = _mm256_set1_pd(e.b[2] * py);
        const __m256d a0 = _mm256_set1_pd(e.a[0]), a1 = _mm256_set1_pd(e.a[1]), a2 = _mm256_set1_pd(e.a[2]);
        const __m256d c0 = _mm256_set1_pd(e.c[0]), c1 = _mm256_set1_pd(e.c[1]), c2 = _mm256_set1_pd(e.c[2]);
        const __m256d zero = _mm256_setzero_pd(), ox = _mm256_set1_pd(sampleX[0]);
        const __m256d step = _mm256_setr_pd(0.0, 1.0, 2.0, 3.0);
        int x = x0;
        for (; x + 3 <= x1; x += 4) {
            const __m256d px = _mm256_add_pd(_mm256_add_pd(_mm256_set1_pd(static_cast<double>(x)), step), ox);
            __m256d m = _mm256_cmp_pd(_mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(a0, px), by0), c0), zero, _CMP_GE_OQ);
            m = _mm256_and_pd(m, _mm256_cmp_pd(_mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(a1, px), by1), c1), zero,
                                               _CMP_GE_OQ));
            m = _mm256_and_pd(m, _mm256_cmp_pd(_mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(a2, px), by2), c2), zero,
                                               _CMP_GE_OQ));
            // Four pixels' masks (0 or 1) as four bytes in one store.
            static constexpr std::uint32_t kSpread[16] = {0x00000000, 0x00000001, 0x00000100, 0x00000101,
                                                          0x00010000, 0x00010001, 0x00010100, 0x00010101,
                                                          0x01000000, 0x01000001, 0x01000100, 0x01000101,
                                                          0x01010000, 0x01010001, 0x01010100, 0x01010101};
            std::memcpy(masks + (x - x0), &kSpread[_mm256_movemask_pd(m)], sizeof(std::uint32_t));
        }
        from = x; // the rest below
    }
#endif
    for (int x = from; x <= x1; ++x) {
        unsigned bits = 0;
        for (int k = 0; k < samples; ++k) {
            bool inside = true;
            for (int j = 0; j < 3; ++j) {
                const double px = static_cast<double>(x) + (e.perSample[j] ? sampleX[k] : 0.5);
                const double py = static_cast<double>(y) + (e.perSample[j] ? sampleY[k] : 0.5);
                inside = inside && e.a[j] * px + e.b[j] * py + e.c[j] >= 0.0;
            }
            bits |= inside ? (1u << k) : 0u;
        }
        masks[x - x0] = static_cast<std::uint8_t>(bits);
    }
}

void SIMPLICIA_SHADE(const SpanSampler& s, const float* u, const float* v, int n, float* out)
{
    if (s.level[0].texels8 != nullptr) {
        shade<true>(s, u, v, n, out);
    } else {
        shade<false>(s, u, v, n, out);
    }
}

} // namespace simplicia::detail
