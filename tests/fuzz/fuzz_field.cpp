// Fuzz target: the blended translation field. The bytes describe up to 8 pairs (kind, source and target
// vertices, a kernel with arbitrary parameters) and up to 16 query points, with coordinates drawn from small
// integers, raw doubles (NaN, Inf, subnormals, 1e308) and a table of edge values. Pairs are kept only if the
// loader would accept them (finite coordinates within 1e9 px, validateSource, validateKernel); points must be
// finite and within 1e9 px too. Property: TranslationField, evaluateFieldFast and FieldCache give finite
// positions for every point, for the forward field and for the inverse one.
#include "core/field_cache.h"
#include "core/translation_field.h"
#include "fuzz_main.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <string>

namespace simplicia::fuzz {
namespace {

constexpr double kMaxCoordinate = 1e9; // the loader's limit (project_io.cpp)

class Bytes {
public:
    Bytes(const std::uint8_t* data, std::size_t size)
        : m_data(data)
        , m_size(size)
    {}

    std::uint8_t byte() { return m_pos < m_size ? m_data[m_pos++] : 0; }

    double number()
    {
        static constexpr double kEdges[] = {0.0,
                                            -0.0,
                                            1e-6,
                                            1e-7,
                                            1.0000001,
                                            0.5,
                                            1e9,
                                            -1e9,
                                            1e9 + 1.0,
                                            999999999.9,
                                            1e-300,
                                            5e-324,
                                            1e300,
                                            -1e308,
                                            std::numeric_limits<double>::infinity(),
                                            -std::numeric_limits<double>::infinity(),
                                            std::numeric_limits<double>::quiet_NaN(),
                                            32768.0,
                                            1e4,
                                            3.0};
        const std::uint8_t mode = byte();
        switch (mode % 4) {
        case 0:
            return static_cast<double>(static_cast<std::int8_t>(byte()));
        case 1: {
            const auto hi = static_cast<std::uint16_t>(byte() << 8);
            return static_cast<double>(static_cast<std::int16_t>(hi | byte())) * 0.25;
        }
        case 2: {
            std::uint64_t bits = 0;
            for (int i = 0; i < 8; ++i) {
                bits = (bits << 8) | byte();
            }
            double d = 0.0;
            std::memcpy(&d, &bits, sizeof d);
            return d;
        }
        default:
            return kEdges[byte() % (sizeof kEdges / sizeof kEdges[0])];
        }
    }

private:
    const std::uint8_t* m_data;
    std::size_t m_size;
    std::size_t m_pos = 0;
};

bool usable(double c)
{
    return std::isfinite(c) && std::abs(c) <= kMaxCoordinate;
}

bool usable(const Simplex& s)
{
    for (int i = 0; i < vertexCount(s.kind); ++i) {
        if (!usable(s.v[static_cast<std::size_t>(i)].x) || !usable(s.v[static_cast<std::size_t>(i)].y)) {
            return false;
        }
    }
    return true;
}

// Built with += only: GCC 12 at -O3 gives a false -Wrestrict for "literal" + std::string.
void appendNumber(std::string& s, const char* label, double v)
{
    s += label;
    s += std::to_string(v);
}

std::string describe(const std::vector<SimplexPair>& pairs, Vec2 x)
{
    std::string s;
    appendNumber(s, "at (", x.x);
    appendNumber(s, ", ", x.y);
    s += ") with";
    for (const auto& p : pairs) {
        s += " [kind ";
        s += std::to_string(vertexCount(p.source.kind));
        for (int i = 0; i < vertexCount(p.source.kind); ++i) {
            const auto k = static_cast<std::size_t>(i);
            appendNumber(s, " ", p.source.v[k].x);
            appendNumber(s, ",", p.source.v[k].y);
            appendNumber(s, "->", p.target.v[k].x);
            appendNumber(s, ",", p.target.v[k].y);
        }
        s += " kernel ";
        s += std::to_string(static_cast<int>(p.weight.kind));
        appendNumber(s, " mu ", p.weight.mu);
        appendNumber(s, " a ", p.weight.a);
        appendNumber(s, " b ", p.weight.b);
        appendNumber(s, " p ", p.weight.p);
        appendNumber(s, " l ", p.weight.l);
        s += "]";
    }
    return s;
}

void requireFinite(std::span<const Vec2> in, std::span<const Vec2> out, const std::vector<SimplexPair>& pairs,
                   const char* who)
{
    for (std::size_t i = 0; i < out.size(); ++i) {
        if (!std::isfinite(out[i].x) || !std::isfinite(out[i].y)) {
            std::string m = who;
            appendNumber(m, " gave (", out[i].x);
            appendNumber(m, ", ", out[i].y);
            m += ") ";
            m += describe(pairs, in[i]);
            fuzzFailure(m);
        }
    }
}

} // namespace

void fuzzOne(const std::uint8_t* data, std::size_t size)
{
    Bytes bytes(data, size);
    const int pairCount = 1 + bytes.byte() % 8;
    const int pointCount = 1 + bytes.byte() % 16;
    std::vector<SimplexPair> pairs;
    for (int k = 0; k < pairCount; ++k) {
        SimplexPair pair;
        pair.source.kind = static_cast<SimplexKind>(1 + bytes.byte() % 3);
        pair.target.kind = pair.source.kind;
        for (int i = 0; i < vertexCount(pair.source.kind); ++i) {
            const auto v = static_cast<std::size_t>(i);
            pair.source.v[v] = Vec2(bytes.number(), bytes.number());
            pair.target.v[v] = Vec2(bytes.number(), bytes.number());
        }
        const std::uint8_t kernel = bytes.byte();
        pair.weight = defaultKernel(static_cast<KernelKind>(kernel % 3));
        // Some parameters from the bytes (the rest keep their defaults), as a project file may give them.
        if (kernel & 0x04) {
            pair.weight.mu = bytes.number();
        }
        if (kernel & 0x08) {
            pair.weight.a = bytes.number();
        }
        if (kernel & 0x10) {
            pair.weight.b = bytes.number();
        }
        if (kernel & 0x20) {
            pair.weight.p = bytes.number();
        }
        if (kernel & 0x40) {
            pair.weight.l = bytes.number();
        }
        // What the loader accepts: anything else is rejected with a message before it reaches the field.
        if (!usable(pair.source) || !usable(pair.target) || !validateSource(pair.source).empty() ||
            !validateKernel(pair.weight).empty()) {
            continue;
        }
        pairs.push_back(pair);
    }
    std::vector<Vec2> points;
    for (int i = 0; i < pointCount; ++i) {
        const Vec2 x(bytes.number(), bytes.number());
        if (usable(x.x) && usable(x.y)) {
            points.push_back(x);
        }
    }
    if (points.empty()) {
        return;
    }
    std::vector<Vec2> out(points.size());

    const TranslationField field(pairs);
    for (std::size_t i = 0; i < points.size(); ++i) {
        out[i] = field(points[i]);
    }
    requireFinite(points, out, pairs, "TranslationField");

    const TranslationField inverse = TranslationField::inverseOf(pairs);
    for (std::size_t i = 0; i < points.size(); ++i) {
        out[i] = inverse(points[i]);
    }
    requireFinite(points, out, pairs, "TranslationField::inverseOf");

    evaluateFieldFast(points, pairs, out);
    requireFinite(points, out, pairs, "evaluateFieldFast");

    const FieldCache cache(points, pairs);
    cache.evaluate(pairs, out);
    requireFinite(points, out, pairs, "FieldCache::evaluate");
}

} // namespace simplicia::fuzz
