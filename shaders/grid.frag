#version 330 core
// The warp pass: the image texture (premultiplied RGBA) at the interpolated rest coordinate, affine (noperspective)
// like the CPU rasteriser. Two filters, as core/texture.h defines them and the CPU's rasteriser computes them:
//   uFilter 0: one bilinear tap of level 0 (GL_LINEAR, clamp to edge), Image::sampleBilinear.
//   uFilter 1: the footprint filter, planFootprint and sampleFootprint: one tap where the pixel's square fits within
//              a texel, else nx x ny bilinear taps spread over the parallelogram the pixel covers in the image (by
//              `spread`, opening out continuously), from the mip level that fits their spacing, trilinear.
// The mip levels are core's MipTexture levels, uploaded as they are; the texture's MIN_FILTER is
// LINEAR_MIPMAP_NEAREST, so textureLod at an integer level samples that level bilinearly.

noperspective in vec2 vTexCoord;

uniform sampler2D uImage;
uniform int uFilter;     // 0 bilinear, 1 footprint
uniform vec2 uImageSize; // level 0, texels
uniform int uLevels;     // mip levels uploaded

out vec4 fragColor;

const float kMinCell = 0.7;
const int kMaxTaps = 4;
const float kExact = 1.0 + 1.0 / 1024.0; // FootprintPlan::kExact
const float kFullSpread = 1.125; // FootprintPlan::kFullSpread

// a and b in normalized coordinates, already scaled by the plan's spread.
vec4 taps(vec2 a, vec2 b, int nx, int ny, float lod)
{
    vec4 sum = vec4(0.0);
    for (int j = 0; j < ny; ++j) {
        float oy = (float(j) + 0.5) / float(ny) - 0.5;
        for (int i = 0; i < nx; ++i) {
            float ox = (float(i) + 0.5) / float(nx) - 0.5;
            sum += textureLod(uImage, vTexCoord + ox * a + oy * b, lod);
        }
    }
    return sum;
}

void main()
{
    if (uFilter == 0) {
        fragColor = textureLod(uImage, vTexCoord, 0.0);
        return;
    }
    // The Jacobian: uv per pixel along x and y (constant over the triangle). Window y runs up where the canvas's
    // runs down, so b has the opposite sign of the CPU's; the taps are symmetric, so the sum is the same.
    vec2 a = dFdx(vTexCoord);
    vec2 b = dFdy(vTexCoord);
    vec2 at = a * uImageSize;
    vec2 bt = b * uImageSize;
    // Within a texel along both of the image's axes, one tap is exact (planFootprint).
    float extent = max(abs(at.x) + abs(bt.x), abs(at.y) + abs(bt.y));
    if (!(extent > kExact)) {
        fragColor = textureLod(uImage, vTexCoord, 0.0);
        return;
    }
    float spread = min(1.0, (extent - kExact) / (kFullSpread - kExact));
    float la = length(at);
    float lb = length(bt);
    float cell = max(max(kMinCell, max(la, lb) * (1.0 / float(kMaxTaps))), min(la, lb) * 0.5);
    int nx = clamp(int(ceil(la / cell)), 1, kMaxTaps);
    int ny = clamp(int(ceil(lb / cell)), 1, kMaxTaps);
    float lod = log2(max(max(la / float(nx), lb / float(ny)), 1e-20));
    int top = max(0, uLevels - 1);
    int level = 0;
    float blend = 0.0;
    if (lod > 0.0) {
        float clamped = min(lod, float(top));
        level = min(int(clamped), top);
        blend = level < top ? clamped - float(level) : 0.0;
    }
    vec4 sum = taps(spread * a, spread * b, nx, ny, float(level));
    if (blend > 0.0) {
        sum = mix(sum, taps(spread * a, spread * b, nx, ny, float(level + 1)), blend);
    }
    fragColor = sum / float(nx * ny);
}
