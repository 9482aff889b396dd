#include "core/texture.h"

#include "core/parallel.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <mutex>
#include <type_traits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace simplicia {

namespace {

// The source texels of one output texel of a 1D area-weighted halving (n -> max(1, n / 2)): output i covers
// [i r, (i + 1) r) of the input, r = n / m, and each input texel weighs its overlap with that interval over r.
struct Taps1D {
    int first = 0;
    int count = 0;
    float w[4] = {0, 0, 0, 0};
};

std::vector<Taps1D> halvingTaps(int n, int m)
{
    std::vector<Taps1D> taps(static_cast<std::size_t>(m));
    const double r = static_cast<double>(n) / m;
    for (int i = 0; i < m; ++i) {
        const double lo = i * r;
        const double hi = (i + 1) * r;
        Taps1D& t = taps[static_cast<std::size_t>(i)];
        t.first = static_cast<int>(std::floor(lo));
        const int last = std::min(n - 1, static_cast<int>(std::ceil(hi)) - 1);
        t.count = last - t.first + 1; // at most 4: r < 3 for every halving (r = 2, or n / floor(n / 2) <= 3)
        for (int k = 0; k < t.count; ++k) {
            const double a = std::max(lo, static_cast<double>(t.first + k));
            const double b = std::min(hi, static_cast<double>(t.first + k + 1));
            t.w[k] = static_cast<float>((b - a) / r);
        }
    }
    return taps;
}

inline std::uint8_t toByte(float v)
{
    const float t = v * 255.0f + 0.5f;
    return static_cast<std::uint8_t>(t > 0.0f ? (t < 255.0f ? t : 255.0f) : 0.0f); // NaN goes to 0
}

inline void store(std::uint8_t* out, float v)
{
    *out = static_cast<std::uint8_t>(std::clamp(v + 0.5f, 0.0f, 255.0f)); // v in steps (0..255)
}
inline void store(float* out, float v)
{
    *out = v;
}

// The padding column and row of a level: copies of the last ones.
template <class T>
void pad(T* texels, std::size_t stride, int w, int h)
{
    for (int y = 0; y < h; ++y) {
        T* row = texels + static_cast<std::size_t>(y) * stride * 4;
        for (int k = 0; k < 4; ++k) {
            row[static_cast<std::size_t>(w) * 4 + k] = row[static_cast<std::size_t>(w - 1) * 4 + k];
        }
    }
    std::copy(texels + static_cast<std::size_t>(h - 1) * stride * 4, texels + static_cast<std::size_t>(h) * stride * 4,
              texels + static_cast<std::size_t>(h) * stride * 4);
}

// The 2 x 2 average of 8-bit texels for the output texels [0, n) of a row from the source rows a and b: the float
// path's (sum * 0.25 + 0.5) truncated is (sum + 2) >> 2 for these integer sums, so this is that path's result. SSE2
// takes two output texels (16 source bytes of each row) at a time. Returns how many texels it did.
std::size_t halveRow8(const std::uint8_t* a, const std::uint8_t* b, std::uint8_t* out, std::size_t n)
{
    std::size_t x = 0;
#if defined(__SSE2__)
    const __m128i zero = _mm_setzero_si128();
    const __m128i two = _mm_set1_epi16(2);
    for (; x + 2 <= n; x += 2) {
        const __m128i ra = _mm_loadu_si128(reinterpret_cast<const __m128i*>(a + 8 * x));
        const __m128i rb = _mm_loadu_si128(reinterpret_cast<const __m128i*>(b + 8 * x));
        // Texels 0 and 1 of the four in 16 bits, then 2 and 3; each row's pair summed with the other row's.
        const __m128i lo = _mm_add_epi16(_mm_unpacklo_epi8(ra, zero), _mm_unpacklo_epi8(rb, zero));
        const __m128i hi = _mm_add_epi16(_mm_unpackhi_epi8(ra, zero), _mm_unpackhi_epi8(rb, zero));
        const __m128i s01 = _mm_add_epi16(lo, _mm_srli_si128(lo, 8)); // lanes 0-3: texel 0 + texel 1
        const __m128i s23 = _mm_add_epi16(hi, _mm_srli_si128(hi, 8));
        const __m128i sum = _mm_unpacklo_epi64(s01, s23);
        const __m128i avg = _mm_srli_epi16(_mm_add_epi16(sum, two), 2);
        _mm_storel_epi64(reinterpret_cast<__m128i*>(out + 4 * x), _mm_packus_epi16(avg, zero));
    }
#else
    (void)a;
    (void)b;
    (void)out;
    (void)n;
#endif
    return x;
}

// One level down, src (w x h, padded rows of `srcStride` texels) -> dst (dw x dh, padded): each texel the area
// average of the texels its square covers, computed in float from the stored values (8-bit steps or floats).
template <class T>
void halve(const T* src, std::size_t srcStride, int w, int h, T* dst, std::size_t dstStride, int dw, int dh)
{
    if (w % 2 == 0 && h % 2 == 0) { // the 2 x 2 average
        parallelFor(
            static_cast<std::size_t>(dh),
            [&](std::size_t begin, std::size_t end) {
                for (std::size_t y = begin; y < end; ++y) {
                    const T* a = src + 2 * y * srcStride * 4;
                    const T* b = a + srcStride * 4;
                    T* out = dst + y * dstStride * 4;
                    std::size_t first = 0;
                    if constexpr (std::is_same_v<T, std::uint8_t>) {
                        first = halveRow8(a, b, out, static_cast<std::size_t>(dw));
                    }
                    for (std::size_t x = first; x < static_cast<std::size_t>(dw); ++x) {
                        for (std::size_t k = 0; k < 4; ++k) {
                            const float sum =
                                (static_cast<float>(a[8 * x + k]) + static_cast<float>(a[8 * x + 4 + k])) +
                                (static_cast<float>(b[8 * x + k]) + static_cast<float>(b[8 * x + 4 + k]));
                            store(out + 4 * x + k, 0.25f * sum);
                        }
                    }
                }
            },
            16);
    } else {
        const std::vector<Taps1D> tx = halvingTaps(w, dw);
        const std::vector<Taps1D> ty = halvingTaps(h, dh);
        parallelFor(
            static_cast<std::size_t>(dh),
            [&](std::size_t begin, std::size_t end) {
                std::vector<float> row(static_cast<std::size_t>(dw) * 4), sum(static_cast<std::size_t>(dw) * 4);
                for (std::size_t y = begin; y < end; ++y) {
                    const Taps1D& vy = ty[y];
                    std::fill(sum.begin(), sum.end(), 0.0f);
                    for (int j = 0; j < vy.count; ++j) {
                        const T* in = src + static_cast<std::size_t>(vy.first + j) * srcStride * 4;
                        for (int x = 0; x < dw; ++x) {
                            const Taps1D& vx = tx[static_cast<std::size_t>(x)];
                            for (int k = 0; k < 4; ++k) {
                                float c = 0.0f;
                                for (int i = 0; i < vx.count; ++i) {
                                    c += vx.w[i] *
                                         static_cast<float>(in[static_cast<std::size_t>(vx.first + i) * 4 + k]);
                                }
                                sum[static_cast<std::size_t>(x) * 4 + k] += vy.w[j] * c;
                            }
                        }
                    }
                    T* out = dst + y * dstStride * 4;
                    for (std::size_t k = 0; k < sum.size(); ++k) {
                        store(out + k, sum[k]);
                    }
                }
            },
            16);
    }
    pad(dst, dstStride, dw, dh);
}

constexpr int kMaxLevels = 17; // 1 + log2(kMaxSide)

} // namespace

struct MipTexture::Slot {
    MipLevel level;
    std::atomic<bool> ready{false};
    std::vector<std::uint8_t, PixelAllocator<std::uint8_t>> texels8;
    PixelBuffer texelsF;
};

struct MipTexture::Lock {
    std::mutex mutex;
};

MipTexture::~MipTexture() = default;

MipTexture::MipTexture(const Image& image)
    : m_slots(new Slot[kMaxLevels])
    , m_lock(std::make_unique<Lock>())
{
    if (image.empty()) {
        return;
    }
    m_width = image.width;
    m_height = image.height;
    for (int w = image.width, h = image.height;; w = std::max(1, w / 2), h = std::max(1, h / 2)) {
        MipLevel& l = m_slots[m_count++].level;
        l.width = w;
        l.height = h;
        l.stride = static_cast<std::size_t>(w) + 1;
        l.scaleX = static_cast<float>(static_cast<double>(w) / image.width);
        l.scaleY = static_cast<float>(static_cast<double>(h) / image.height);
        if ((w == 1 && h == 1) || m_count == kMaxLevels) {
            break;
        }
    }
    // Level 0 in 8 bits, checking on the way that every value is a multiple of 1/255 (within float rounding of the
    // decoder's k / 255); in floats if one is not.
    Slot& top = m_slots[0];
    const std::size_t w = static_cast<std::size_t>(image.width), h = static_cast<std::size_t>(image.height);
    const std::size_t stride = top.level.stride;
    top.texels8.resize(stride * (h + 1) * 4);
    std::atomic<bool> exact{true};
    parallelFor(
        h,
        [&](std::size_t begin, std::size_t end) {
            for (std::size_t y = begin; y < end && exact.load(std::memory_order_relaxed); ++y) {
                const float* in = image.rgba.data() + y * w * 4;
                std::uint8_t* out = top.texels8.data() + y * stride * 4;
                bool off = false;
                std::size_t k = 0;
#if defined(__SSE2__)
                // 16 values at a time, with toByte's arithmetic (clamped with max first, so NaN goes to 0).
                const __m128 k255 = _mm_set1_ps(255.0f), half = _mm_set1_ps(0.5f), zero = _mm_setzero_ps();
                const __m128 tol = _mm_set1_ps(1e-3f), negTol = _mm_set1_ps(-1e-3f);
                __m128 fine = _mm_castsi128_ps(_mm_set1_epi32(-1));
                for (; k + 16 <= w * 4; k += 16) {
                    __m128i q[4];
                    for (int j = 0; j < 4; ++j) {
                        const __m128 v = _mm_mul_ps(_mm_loadu_ps(in + k + 4 * j), k255);
                        q[j] = _mm_cvttps_epi32(_mm_min_ps(_mm_max_ps(_mm_add_ps(v, half), zero), k255));
                        const __m128 d = _mm_sub_ps(v, _mm_cvtepi32_ps(q[j]));
                        fine = _mm_and_ps(fine, _mm_and_ps(_mm_cmplt_ps(d, tol), _mm_cmpgt_ps(d, negTol)));
                    }
                    const __m128i bytes = _mm_packus_epi16(_mm_packs_epi32(q[0], q[1]), _mm_packs_epi32(q[2], q[3]));
                    _mm_storeu_si128(reinterpret_cast<__m128i*>(out + k), bytes);
                }
                off = _mm_movemask_ps(fine) != 0xF;
#endif
                for (; k < w * 4; ++k) {
                    const float v = in[k] * 255.0f;
                    const std::uint8_t q = toByte(in[k]);
                    const float d = v - static_cast<float>(q);
                    off |= !(d < 1e-3f && d > -1e-3f); // NaN is off too
                    out[k] = q;
                }
                if (off) {
                    exact = false;
                }
            }
        },
        16);
    m_eightBit = exact;
    if (m_eightBit) {
        pad(top.texels8.data(), stride, image.width, image.height);
        top.level.texels8 = top.texels8.data();
    } else {
        top.texels8 = {};
        top.texelsF.resize(stride * (h + 1) * 4);
        for (std::size_t y = 0; y < h; ++y) {
            std::copy(image.rgba.data() + y * w * 4, image.rgba.data() + (y + 1) * w * 4,
                      top.texelsF.data() + y * stride * 4);
        }
        pad(top.texelsF.data(), stride, image.width, image.height);
        top.level.texelsF = top.texelsF.data();
    }
    top.ready = true;
}

void MipTexture::make(int l) const
{
    Slot& slot = m_slots[l];
    const MipLevel& above = level(l - 1);
    MipLevel& m = slot.level;
    const std::size_t texels = m.stride * (static_cast<std::size_t>(m.height) + 1) * 4;
    if (m_eightBit) {
        slot.texels8.resize(texels);
        halve(above.texels8, above.stride, above.width, above.height, slot.texels8.data(), m.stride, m.width, m.height);
        m.texels8 = slot.texels8.data();
    } else {
        slot.texelsF.resize(texels);
        halve(above.texelsF, above.stride, above.width, above.height, slot.texelsF.data(), m.stride, m.width, m.height);
        m.texelsF = slot.texelsF.data();
    }
}

const MipLevel& MipTexture::level(int l) const
{
    Slot& slot = m_slots[l];
    if (!slot.ready.load(std::memory_order_acquire)) {
        const std::lock_guard guard(m_lock->mutex);
        if (!slot.ready.load(std::memory_order_relaxed)) {
            // level(l - 1) inside make() takes the lock again only if l - 1 is not ready: make the chain top-down.
            for (int k = 1; k <= l; ++k) {
                if (!m_slots[k].ready.load(std::memory_order_relaxed)) {
                    make(k);
                    m_slots[k].ready.store(true, std::memory_order_release);
                }
            }
        }
    }
    return slot.level;
}

void MipTexture::copyLevel(int l, float* out) const
{
    const MipLevel& lv = level(l);
    for (int y = 0; y < lv.height; ++y) {
        float* row = out + static_cast<std::size_t>(y) * static_cast<std::size_t>(lv.width) * 4;
        const std::size_t n = static_cast<std::size_t>(lv.width) * 4;
        if (lv.texels8) {
            const std::uint8_t* in = lv.texels8 + static_cast<std::size_t>(y) * lv.stride * 4;
            for (std::size_t k = 0; k < n; ++k) {
                row[k] = static_cast<float>(in[k]) * (1.0f / 255.0f);
            }
        } else {
            std::memcpy(row, lv.texelsF + static_cast<std::size_t>(y) * lv.stride * 4, n * sizeof(float));
        }
    }
}

std::size_t MipTexture::bytes() const
{
    std::size_t total = 0;
    for (int l = 0; l < m_count; ++l) {
        if (m_slots[l].ready.load(std::memory_order_acquire)) {
            total += m_slots[l].texels8.size() + m_slots[l].texelsF.size() * sizeof(float);
        }
    }
    return total;
}

FootprintPlan planFootprint(Vec2 a, Vec2 b, int levelCount)
{
    // In float, as shaders/grid.frag computes it.
    const float la = std::sqrt(static_cast<float>(a.x * a.x + a.y * a.y));
    const float lb = std::sqrt(static_cast<float>(b.x * b.x + b.y * b.y));
    FootprintPlan plan;
    if (!std::isfinite(la) || !std::isfinite(lb)) {
        return plan;
    }
    // The footprint's extent along the image's axes: where it fits within a texel (identity, magnification, a turn
    // by a multiple of 90 degrees) one tap at the preimage is exact; from there to kFullSpread the taps spread out
    // from the preimage to the whole footprint, so the picture changes continuously with the warp.
    const float extent = std::max(std::abs(static_cast<float>(a.x)) + std::abs(static_cast<float>(b.x)),
                                  std::abs(static_cast<float>(a.y)) + std::abs(static_cast<float>(b.y)));
    if (!(extent > FootprintPlan::kExact)) {
        return plan; // one tap of level 0
    }
    plan.spread =
        std::min(1.0f, (extent - FootprintPlan::kExact) / (FootprintPlan::kFullSpread - FootprintPlan::kExact));
    const float cell = std::max(std::max(FootprintPlan::kMinCell, std::max(la, lb) * (1.0f / FootprintPlan::kMaxTaps)),
                                std::min(la, lb) * 0.5f);
    // ceil without libm: la / cell is in [0, kMaxTaps] (+ rounding).
    const auto taps = [](float r) {
        const int t = static_cast<int>(r);
        return std::clamp(static_cast<float>(t) < r ? t + 1 : t, 1, FootprintPlan::kMaxTaps);
    };
    plan.nx = taps(la / cell);
    plan.ny = taps(lb / cell);
    const float spacing = std::max(la / static_cast<float>(plan.nx), lb / static_cast<float>(plan.ny));
    if (!(spacing > 1.0f)) {
        return plan; // lod <= 0: level 0
    }
    const float lod = std::log2(spacing);
    const int top = std::max(0, levelCount - 1);
    if (lod > 0.0f) {
        const float clamped = std::min(lod, static_cast<float>(top));
        plan.level = std::min(static_cast<int>(clamped), top);
        plan.blend = plan.level < top ? clamped - static_cast<float>(plan.level) : 0.0f;
    }
    return plan;
}

void sampleLevel(const MipTexture& texture, int l, float x, float y, float* out)
{
    const MipLevel& level = texture.level(l);
    const float maxX = static_cast<float>(level.width - 1), maxY = static_cast<float>(level.height - 1);
    const float sx = x * level.scaleX - 0.5f, sy = y * level.scaleY - 0.5f;
    const float fx = sx > 0.0f ? (sx < maxX ? sx : maxX) : 0.0f; // NaN goes to 0
    const float fy = sy > 0.0f ? (sy < maxY ? sy : maxY) : 0.0f;
    const int x0 = static_cast<int>(fx), y0 = static_cast<int>(fy);
    const float tx = fx - static_cast<float>(x0), ty = fy - static_cast<float>(y0);
    const std::size_t i00 = (static_cast<std::size_t>(y0) * level.stride + static_cast<std::size_t>(x0)) * 4;
    const std::size_t i01 = i00 + level.stride * 4;
    for (int k = 0; k < 4; ++k) {
        float t00, t10, t01, t11;
        if (level.texels8) {
            t00 = level.texels8[i00 + k];
            t10 = level.texels8[i00 + 4 + k];
            t01 = level.texels8[i01 + k];
            t11 = level.texels8[i01 + 4 + k];
        } else {
            t00 = level.texelsF[i00 + k];
            t10 = level.texelsF[i00 + 4 + k];
            t01 = level.texelsF[i01 + k];
            t11 = level.texelsF[i01 + 4 + k];
        }
        // Down, then across, as the rasteriser's inner loop does.
        const float left = t00 + (t01 - t00) * ty;
        const float right = t10 + (t11 - t10) * ty;
        out[k] = (left + (right - left) * tx) * (level.texels8 ? 1.0f / 255.0f : 1.0f);
    }
}

void sampleFootprint(const MipTexture& texture, const FootprintPlan& plan, Vec2 uv, Vec2 a, Vec2 b, float* out)
{
    float sum[2][4] = {{0, 0, 0, 0}, {0, 0, 0, 0}};
    const int levels = plan.blend > 0.0f ? 2 : 1;
    for (int j = 0; j < plan.ny; ++j) {
        const double oy = (j + 0.5) / plan.ny - 0.5;
        for (int i = 0; i < plan.nx; ++i) {
            const double ox = (i + 0.5) / plan.nx - 0.5;
            const Vec2 p = uv + static_cast<double>(plan.spread) * (ox * a + oy * b);
            for (int l = 0; l < levels; ++l) {
                float c[4];
                sampleLevel(texture, plan.level + l, static_cast<float>(p.x), static_cast<float>(p.y), c);
                for (int k = 0; k < 4; ++k) {
                    sum[l][k] += c[k];
                }
            }
        }
    }
    const float norm = 1.0f / static_cast<float>(plan.nx * plan.ny);
    for (int k = 0; k < 4; ++k) {
        out[k] = levels == 2 ? (sum[0][k] + (sum[1][k] - sum[0][k]) * plan.blend) * norm : sum[0][k] * norm;
    }
}

std::uint64_t imageFingerprint(const Image& image)
{
    std::uint64_t h = 1469598103934665603ull;
    const std::size_t n = image.rgba.size();
    const std::size_t step = std::max<std::size_t>(1, n / 262144) | 1; // odd, so it visits every channel
    for (std::size_t i = 0; i < n; i += step) {
        std::uint32_t bits = 0;
        std::memcpy(&bits, &image.rgba[i], sizeof bits);
        h = (h ^ bits) * 1099511628211ull;
    }
    return h;
}

const MipTexture& TextureCache::get(std::size_t index, const Image& image, std::int64_t frame)
{
    if (m_slots.size() <= index) {
        m_slots.resize(index + 1);
    }
    Slot& s = m_slots[index];
    // A footage frame is known by its number (its pixels change in place); a still by a fingerprint of its pixels.
    const std::uint64_t fingerprint = frame >= 0 ? 0 : imageFingerprint(image);
    if (!s.texture || s.data != image.rgba.data() || s.width != image.width || s.height != image.height ||
        s.fingerprint != fingerprint || s.frame != frame) {
        s.texture.reset(); // before the new one is made: the two are never held at once
        s.texture = std::make_unique<MipTexture>(image);
        s.data = image.rgba.data();
        s.width = image.width;
        s.height = image.height;
        s.fingerprint = fingerprint;
        s.frame = frame;
    }
    return *s.texture;
}

} // namespace simplicia
