#pragma once
// Filtered texture sampling shared by both renderers (docs/math.md, "Filtering"): an image's mip chain and the
// footprint filter, which averages the image over the preimage of each canvas pixel. The GL renderer uploads these
// very levels and shaders/grid.frag repeats planFootprint and sampleFootprint, so both backends filter alike.
#include "core/image.h"
#include "core/simplex.h"

#include <cstdint>
#include <memory>
#include <vector>

namespace simplicia {

/// How the forward grid's texture is sampled (CPU RasterOptions and GlOptions::mipmaps).
enum class TextureFilter {
    /// One bilinear tap of the full-resolution image at the pixel centre (GL_LINEAR, GL_CLAMP_TO_EDGE): an identity
    /// warp reproduces the image exactly, but a squeezed region aliases.
    Bilinear,
    /// The default: where the warp minifies, the average of the image over the parallelogram that the pixel's
    /// square covers in the image (from the moved grid's Jacobian, constant over a triangle), taken with nx x ny
    /// bilinear taps spread over it from the mip level that fits their spacing (trilinear between levels): what a
    /// render supersampled at many samples a pixel and box-filtered down converges to there. Where the pixel's
    /// square fits within a texel (identity, magnification) it is one bilinear tap, as Bilinear: an identity warp
    /// reproduces the image exactly. In between the taps open out continuously (planFootprint).
    Footprint,
};

/// One level of a MipTexture: RGBA texels, 8-bit or float, premultiplied, rows top-down, with one extra column and
/// one extra row that repeat the last ones, so that a bilinear tap reads (x0, x0 + 1) x (y0, y0 + 1) without a
/// bounds check and gets clamp-to-edge for free.
struct MipLevel {
    int width = 0;
    int height = 0;
    std::size_t stride = 0; ///< texels per stored row: width + 1
    float scaleX = 1.0f;    ///< width / the level-0 width: a level-0 texel coordinate times this is one of this level
    float scaleY = 1.0f;
    const std::uint8_t* texels8 = nullptr; ///< 8-bit storage (MipTexture::eightBit()), else nullptr
    const float* texelsF = nullptr;        ///< float storage, else nullptr
};

/// An image's mip chain as GL lays it out: level l is max(1, floor(w / 2^l)) x max(1, floor(h / 2^l)), down to
/// 1 x 1, each texel the area-weighted average of the texels of the level above that its square covers (the 2x2
/// average where the sizes halve exactly). Stored in 8 bits a channel when every value of the image is a multiple
/// of 1/255 (what an 8-bit PNG or JPEG decodes to; level 0 is then exact and each smaller level is made from the
/// one above and rounded to the nearest step), in floats otherwise. Level 0 is made at construction, the others
/// when first asked for (level() is thread-safe): a still that minifies nothing never makes them.
class MipTexture {
public:
    explicit MipTexture(const Image& image);
    MipTexture(const MipTexture&) = delete;
    MipTexture& operator=(const MipTexture&) = delete;
    ~MipTexture();

    bool empty() const { return m_count == 0; }
    bool eightBit() const { return m_eightBit; }
    /// Levels of the whole chain (made or not).
    int levelCount() const { return m_count; }
    /// Level l, made first if it was not (with the levels above it).
    const MipLevel& level(int l) const;
    int width() const { return m_width; }
    int height() const { return m_height; }
    /// Level l as float RGBA, rows top-down without the padding (width * height * 4 floats): what GL uploads.
    void copyLevel(int l, float* out) const;
    /// Bytes held by the levels made so far.
    std::size_t bytes() const;

private:
    struct Slot;
    void make(int l) const;

    bool m_eightBit = false;
    int m_width = 0;
    int m_height = 0;
    int m_count = 0;
    std::unique_ptr<Slot[]> m_slots;
    struct Lock;
    std::unique_ptr<Lock> m_lock;
};

/// The footprint filter's plan for one triangle, from the Jacobian of its texture coordinate: a = d(uv)/dx and
/// b = d(uv)/dy in level-0 texels per canvas pixel. First the footprint's extent along the image's axes,
///     e = max(|a.x| + |b.x|, |a.y| + |b.y|):
/// where e <= kExact the pixel's square fits within a texel (an identity warp, a magnification, a turn by a
/// multiple of 90 degrees) and the plan is one bilinear tap of level 0 at the preimage, exactly the unfiltered
/// picture (an identity warp reproduces the image). Above it, with la = |a|, lb = |b|:
///     cell = max(kMinCell, max(la, lb) / kMaxTaps, min(la, lb) / 2),
///     nx = clamp(ceil(la / cell), 1, kMaxTaps),  ny = clamp(ceil(lb / cell), 1, kMaxTaps),
///     lod = log2(max(la / nx, lb / ny)), clamped to [0, levels - 1],
///     spread = min(1, (e - kExact) / (kFullSpread - kExact)),
/// and the taps sit at spread times their place over the footprint: they open out from the preimage as the warp
/// starts to minify, so the picture changes continuously (no seam where one triangle is just inside a texel and its
/// neighbour just outside), and cover the whole footprint from e = kFullSpread on. So an unscaled region or a
/// magnified one takes one tap, a region turned by 35 degrees (e = 1.39) 2 x 2 taps over its whole footprint, a
/// squeezed one up to 4 taps along the squeezed axis, and a minified one 2 x 2 taps of a smaller level, trilinear
/// when lod is fractional. The same arithmetic runs in shaders/grid.frag.
struct FootprintPlan {
    static constexpr float kMinCell = 0.7f; ///< texels between taps below which one tap fewer is enough
    static constexpr int kMaxTaps = 4;      ///< taps along one axis at most
    /// Extent (texels) up to which one tap is exact; above 1 by far more than float rounding of an identity.
    static constexpr float kExact = 1.0f + 1.0f / 1024.0f;
    static constexpr float kFullSpread = 1.125f; ///< extent (texels) from which the taps cover the whole footprint
    int nx = 1;
    int ny = 1;
    int level = 0;      ///< the finer mip level sampled
    float blend = 0.f;  ///< weight of level + 1 (trilinear); 0 samples `level` alone
    float spread = 0.f; ///< how far the taps sit out towards the footprint's edges (0: all at the preimage)
};
FootprintPlan planFootprint(Vec2 a, Vec2 b, int levelCount);

/// Bilinear sample of level l at level-0 texel coordinates (x, y) (texel centres at +0.5), clamped to the edge:
/// what textureLod(image, (x / w, y / h), l) returns with GL_LINEAR filtering. Written to out[0..3].
void sampleLevel(const MipTexture& texture, int l, float x, float y, float* out);

/// The footprint filter at uv (level-0 texels) for a pixel whose Jacobian is (a, b) (see planFootprint): the mean
/// of the plan's taps at uv + spread (((i + 0.5) / nx - 0.5) a + ((j + 0.5) / ny - 0.5) b). The reference the rasteriser's
/// inner loops are tested against.
void sampleFootprint(const MipTexture& texture, const FootprintPlan& plan, Vec2 uv, Vec2 a, Vec2 b, float* out);

/// Mip chains of a project's images kept across frames (a clip samples the same images every frame), keyed by
/// the image's storage, size, a fingerprint of its pixels and the footage frame it holds (ProjectImages::frames; -1
/// for a still: a video image's pixels change in place, where a sampled fingerprint could miss a small change), like
/// the GL renderer's textures. Not thread-safe.
class TextureCache {
public:
    const MipTexture& get(std::size_t index, const Image& image, std::int64_t frame = -1);

private:
    struct Slot {
        const float* data = nullptr;
        int width = 0;
        int height = 0;
        std::uint64_t fingerprint = 0;
        std::int64_t frame = -1;
        std::unique_ptr<MipTexture> texture;
    };
    std::vector<Slot> m_slots;
};

/// A cheap fingerprint of an image's pixels (at most ~256k of its floats), for caches keyed by content.
std::uint64_t imageFingerprint(const Image& image);

} // namespace simplicia
