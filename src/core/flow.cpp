#include "core/flow.h"

#include "core/parallel.h"
#include "core/weight_kernel.h"

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

namespace simplicia {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// The basis in which a pair's local coordinates (u, v) are taken: x = s0 + u e1 + v e2 (TranslationField's du, dv
// are its dual). Lines: e1 = Q - P, e2 = perp(Q - P) / |Q - P|; triangles: the edges from s0.
void localBasis(const Simplex& s, Vec2& e1, Vec2& e2)
{
    if (s.kind == SimplexKind::Line) {
        const Vec2 d = s.v[1] - s.v[0];
        e1 = d;
        e2 = perp(d) / glm::length(d);
    } else {
        e1 = s.v[1] - s.v[0];
        e2 = s.v[2] - s.v[0];
    }
}

double maxAbs(const glm::dmat2& m)
{
    return std::max({std::abs(m[0][0]), std::abs(m[0][1]), std::abs(m[1][0]), std::abs(m[1][1])});
}

// e^L and phi1(L) = sum_n L^n / (n+1)! together, by scaling and squaring: Taylor series for L / 2^k, then
// e^(2X) = (e^X)^2 and phi1(2X) = phi1(X) (e^X + I) / 2.
void expPhi1(const glm::dmat2& L, glm::dmat2& E, glm::dmat2& F)
{
    int k = 0;
    const double norm = maxAbs(L);
    if (norm > 0.25) {
        k = std::min(60, static_cast<int>(std::ceil(std::log2(norm / 0.25))));
    }
    const glm::dmat2 X = L * std::ldexp(1.0, -k);
    const glm::dmat2 I(1.0);
    // phi1(X) = I + X/2! + X^2/3! + ...; e^X = I + X phi1(X).
    glm::dmat2 term(1.0);
    F = glm::dmat2(1.0);
    for (int n = 1; n <= 14; ++n) {
        term = term * X / static_cast<double>(n + 1);
        F += term;
    }
    E = I + X * F;
    for (int i = 0; i < k; ++i) {
        F = F * (E + I) * 0.5;
        E = E * E;
    }
}

// The principal logarithm of a 2x2 matrix with det > 0 and no negative real eigenvalue, by its eigenvalues:
// A - m I = N is traceless with N^2 = disc I, so log A = p I + q N.
std::optional<glm::dmat2> logLinear(const glm::dmat2& A)
{
    const double tr = A[0][0] + A[1][1];
    const double det = glm::determinant(A);
    if (!(det > 0.0) || !std::isfinite(tr)) {
        return std::nullopt;
    }
    const double m = 0.5 * tr;
    const double disc = m * m - det;
    const glm::dmat2 N = A - glm::dmat2(m);
    double p, q;
    if (disc >= 0.0) {
        // real eigenvalues m +- s, both positive for a real logarithm
        const double s = std::sqrt(disc);
        if (!(m - s > 0.0)) {
            return std::nullopt;
        }
        p = 0.5 * (std::log(m + s) + std::log(m - s));
        const double r = s / m;
        q = r < 1e-6 ? (1.0 + r * r / 3.0) / m : std::atanh(r) / s;
    } else {
        // complex eigenvalues m +- i s = sqrt(det) e^(+-i theta), theta in (0, pi)
        const double s = std::sqrt(-disc);
        const double theta = std::atan2(s, m);
        p = 0.5 * std::log(det);
        q = (m > 0.0 && s < 1e-6 * m) ? (1.0 - (s * s) / (3.0 * m * m)) / m : theta / s;
    }
    return glm::dmat2(p) + q * N;
}

// b with phi1(L) b = t, or empty when phi1(L) is (nearly) singular: an eigenvalue of L at 2 pi i k, k != 0.
std::optional<Vec2> velocityTranslation(const glm::dmat2& L, Vec2 t)
{
    glm::dmat2 E, F;
    expPhi1(L, E, F);
    const double det = glm::determinant(F);
    if (!(std::abs(det) > 1e-9 * std::max(1.0, maxAbs(F) * maxAbs(F)))) {
        return std::nullopt;
    }
    return glm::inverse(F) * t;
}

} // namespace

bool isSimilarity(const glm::dmat2& A)
{
    // A = [a -b; b a] (glm is column-major: A[col][row])
    const double scale = maxAbs(A);
    return std::abs(A[0][0] - A[1][1]) + std::abs(A[0][1] + A[1][0]) <= 1e-9 * scale;
}

Affine2 pairAffine(const SimplexPair& pair)
{
    const Simplex& s = pair.source;
    const Simplex& t = pair.target;
    Affine2 m;
    if (s.kind == SimplexKind::Point) {
        m.t = t.v[0] - s.v[0];
        return m;
    }
    // x' = T0 + u T1 + v T2 with u = r·du, v = r·dv, r = x - s0: A = T1 du^T + T2 dv^T.
    Vec2 du, dv, T1, T2;
    if (s.kind == SimplexKind::Line) {
        const Vec2 d = s.v[1] - s.v[0];
        const double len = glm::length(d);
        du = d / (len * len);
        dv = perp(d) / len;
        const Vec2 dt = t.v[1] - t.v[0];
        const double lenT = glm::length(dt);
        T1 = dt;
        T2 = lenT >= kMinLineLength ? perp(dt) / lenT : perp(d) / len;
    } else {
        const Vec2 e1 = s.v[1] - s.v[0];
        const Vec2 e2 = s.v[2] - s.v[0];
        const double det = cross(e1, e2);
        du = Vec2(e2.y, -e2.x) / det;
        dv = Vec2(-e1.y, e1.x) / det;
        T1 = t.v[1] - t.v[0];
        T2 = t.v[2] - t.v[0];
    }
    for (int c = 0; c < 2; ++c) {
        for (int r = 0; r < 2; ++r) {
            m.A[c][r] = T1[r] * du[c] + T2[r] * dv[c];
        }
    }
    m.t = t.v[0] - m.A * s.v[0];
    return m;
}

std::optional<Affine2> logAffine(const Affine2& m, std::optional<double> turn)
{
    const glm::dmat2& A = m.A;
    const double det = glm::determinant(A);
    if (!(det > 0.0) || !std::isfinite(det) || !std::isfinite(m.t.x) || !std::isfinite(m.t.y)) {
        return std::nullopt;
    }
    if (isSimilarity(A)) {
        // A = s R(theta): log A = log s I + theta J, J = [0 -1; 1 0]; theta from the track when it is given.
        const double principal = std::atan2(A[0][1], A[0][0]);
        const double logS = 0.5 * std::log(det);
        auto withAngle = [&](double theta) -> std::optional<Affine2> {
            glm::dmat2 L(logS);
            L[0][1] = theta;
            L[1][0] = -theta;
            const auto b = velocityTranslation(L, m.t);
            if (!b) {
                return std::nullopt;
            }
            return Affine2{L, *b};
        };
        if (turn && std::isfinite(*turn)) {
            const double whole = principal + kTwoPi * std::round((*turn - principal) / kTwoPi);
            if (whole != principal) {
                if (auto l = withAngle(whole)) {
                    return l;
                }
            }
        }
        return withAngle(principal);
    }
    const auto L = logLinear(A);
    if (!L) {
        return std::nullopt;
    }
    const auto b = velocityTranslation(*L, m.t);
    if (!b) {
        return std::nullopt;
    }
    return Affine2{*L, *b};
}

Affine2 expAffine(const Affine2& velocity)
{
    glm::dmat2 E, F;
    expPhi1(velocity.A, E, F);
    return Affine2{E, F * velocity.t};
}

FlowTerms flowTerms(const std::vector<SimplexPair>& pairs)
{
    FlowTerms out;
    out.pairs.reserve(pairs.size());
    out.frames.reserve(pairs.size());
    for (std::size_t k = 0; k < pairs.size(); ++k) {
        const SimplexPair& pair = pairs[k];
        const auto log = logAffine(pairAffine(pair), pair.turn);
        if (!log) {
            out.dropped.push_back(k);
            continue;
        }
        TargetFrame f;
        if (pair.source.kind == SimplexKind::Point) {
            f.t0 = log->t; // a translation's logarithm is itself: x + t
        } else {
            // x + L x + b in the pair's local coordinates: (I + L)(s0 + u e1 + v e2) + b
            Vec2 e1, e2;
            localBasis(pair.source, e1, e2);
            const glm::dmat2 B = glm::dmat2(1.0) + log->A;
            f.t0 = B * pair.source.v[0] + log->t;
            f.t1 = B * e1;
            f.t2 = B * e2;
        }
        out.pairs.push_back(pair);
        out.frames.push_back(f);
    }
    return out;
}

VelocityField::VelocityField(const std::vector<SimplexPair>& pairs)
{
    for (std::size_t k = 0; k < pairs.size(); ++k) {
        const auto log = logAffine(pairAffine(pairs[k]), pairs[k].turn);
        if (!log) {
            m_dropped.push_back(k);
            continue;
        }
        m_pairs.push_back(pairs[k]);
        m_logs.push_back(*log);
    }
}

Vec2 VelocityField::operator()(Vec2 x) const
{
    const std::size_t n = m_pairs.size();
    if (n == 0) {
        return Vec2(0.0);
    }
    std::vector<double> logw(n);
    double maxLog = -std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < n; ++k) {
        const Simplex& s = m_pairs[k].source;
        logw[k] = logWeight(m_pairs[k].weight, distanceToSimplex(s, x), simplexLength(s));
        maxLog = std::max(maxLog, logw[k]);
    }
    Vec2 sum(0.0);
    double sumW = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
        const double w = std::exp(logw[k] - maxLog);
        sum += w * m_logs[k].apply(x);
        sumW += w;
    }
    return sum / sumW;
}

int flowSquarings(double maxSpeed)
{
    if (!(maxSpeed > kFlowStepPx)) {
        return 0;
    }
    if (!std::isfinite(maxSpeed)) {
        return kMaxFlowSquarings;
    }
    return std::clamp(static_cast<int>(std::ceil(std::log2(maxSpeed / kFlowStepPx))), 0, kMaxFlowSquarings);
}

namespace {

// Lookups of a per-vertex field on a rectilinear lattice, clamped at its edge, by tensor-product cubic Lagrange
// interpolation on the 4 x 4 nearest lines (shifted inwards at the lattice's edges): exact for cubics, so it misses a
// smooth field by O(h^4) where bilinear interpolation misses by O(h^2). Per axis, a bucket table finds the cell in
// constant time and the Lagrange denominators are kept per stencil.
class AxisStencils {
public:
    explicit AxisStencils(std::span<const double> lines)
        : m_lines(lines)
    {
        const std::size_t n = lines.size();
        m_lo = lines.front();
        m_hi = lines.back();
        // Buckets no wider than the narrowest cell, at most 8 per line.
        double narrowest = m_hi - m_lo;
        for (std::size_t i = 0; i + 1 < n; ++i) {
            narrowest = std::min(narrowest, lines[i + 1] - lines[i]);
        }
        const std::size_t buckets =
            std::clamp<std::size_t>(static_cast<std::size_t>(std::ceil((m_hi - m_lo) / narrowest)), 1, 8 * n);
        m_scale = static_cast<double>(buckets) / (m_hi - m_lo);
        m_bucket.resize(buckets + 1);
        std::size_t i = 0;
        for (std::size_t b = 0; b <= buckets; ++b) {
            const double x = m_lo + static_cast<double>(b) / m_scale;
            while (i + 2 < n && lines[i + 1] <= x) {
                ++i;
            }
            m_bucket[b] = static_cast<std::uint32_t>(i);
        }
        if (n >= 4) {
            m_invDen.resize(4 * (n - 3));
            for (std::size_t i0 = 0; i0 + 3 < n; ++i0) {
                for (int a = 0; a < 4; ++a) {
                    double den = 1.0;
                    for (int b = 0; b < 4; ++b) {
                        if (b != a) {
                            den *= lines[i0 + a] - lines[i0 + b];
                        }
                    }
                    m_invDen[4 * i0 + a] = 1.0 / den;
                }
            }
        }
    }

    // The cell [lines[i], lines[i+1]] holding x (clamped into the lattice).
    std::size_t cell(double& x) const
    {
        x = std::clamp(x, m_lo, m_hi);
        const auto b = std::min(static_cast<std::size_t>((x - m_lo) * m_scale), m_bucket.size() - 1);
        std::size_t i = m_bucket[b];
        while (i + 2 < m_lines.size() && m_lines[i + 1] <= x) {
            ++i;
        }
        return i;
    }

    // The first of the 4 stencil lines around x and their Lagrange weights there.
    std::size_t stencil(double x, double w[4]) const
    {
        const std::size_t i = cell(x);
        const std::size_t i0 = std::min(i > 0 ? i - 1 : 0, m_lines.size() - 4);
        const double* l = &m_lines[i0];
        const double d0 = x - l[0], d1 = x - l[1], d2 = x - l[2], d3 = x - l[3];
        const double* inv = &m_invDen[4 * i0];
        w[0] = d1 * d2 * d3 * inv[0];
        w[1] = d0 * d2 * d3 * inv[1];
        w[2] = d0 * d1 * d3 * inv[2];
        w[3] = d0 * d1 * d2 * inv[3];
        return i0;
    }

    std::span<const double> lines() const { return m_lines; }

private:
    std::span<const double> m_lines;
    double m_lo = 0.0, m_hi = 0.0, m_scale = 1.0;
    std::vector<std::uint32_t> m_bucket;
    std::vector<double> m_invDen;
};

struct LatticeLookup {
    AxisStencils ax, ay;
    Similarity toImage;

    Vec2 operator()(std::span<const Vec2> field, Vec2 canvasPoint) const
    {
        Vec2 p = toImage.apply(canvasPoint);
        const std::size_t nx = ax.lines().size();
        if (nx >= 4 && ay.lines().size() >= 4) {
            double wx[4], wy[4];
            const std::size_t i0 = ax.stencil(p.x, wx);
            const std::size_t j0 = ay.stencil(p.y, wy);
            Vec2 sum(0.0);
            for (std::size_t b = 0; b < 4; ++b) {
                const Vec2* row = &field[(j0 + b) * nx + i0];
                sum += wy[b] * (wx[0] * row[0] + wx[1] * row[1] + wx[2] * row[2] + wx[3] * row[3]);
            }
            return sum;
        }
        // Fewer than 4 lines on an axis: bilinear.
        const std::size_t i = ax.cell(p.x);
        const std::size_t j = ay.cell(p.y);
        const std::span<const double> xs = ax.lines(), ys = ay.lines();
        const double fx = (p.x - xs[i]) / (xs[i + 1] - xs[i]);
        const double fy = (p.y - ys[j]) / (ys[j + 1] - ys[j]);
        const std::size_t a = j * nx + i;
        const Vec2 top = field[a] + fx * (field[a + 1] - field[a]);
        const Vec2 bottom = field[a + nx] + fx * (field[a + nx + 1] - field[a + nx]);
        return top + fy * (bottom - top);
    }
};

} // namespace

int flowOnLattice(std::span<const double> xs, std::span<const double> ys, const Placement& placement,
                  std::span<const Vec2> placed, std::span<const Vec2> velocity, std::span<Vec2> moved, int squarings)
{
    const std::size_t n = placed.size();
    if (squarings < 0) {
        double maxSpeed = 0.0;
        for (const Vec2& v : velocity) {
            maxSpeed = std::max(maxSpeed, glm::length(v));
        }
        squarings = flowSquarings(maxSpeed);
    }
    if (xs.size() < 2 || ys.size() < 2) {
        for (std::size_t i = 0; i < n; ++i) {
            moved[i] = placed[i] + velocity[i];
        }
        return 0;
    }
    const LatticeLookup lookup{AxisStencils(xs), AxisStencils(ys), placement.inverse()};
    const double h = std::ldexp(1.0, -squarings);
    std::vector<Vec2> d(n), next(n);
    // Small lattices (the editor's drag preview) stay on the calling thread: a hand-off per squaring costs more there.
    constexpr std::size_t kChunk = 16384;
    // d_0 = h v(x + h v(x) / 2): one midpoint step of the flow for time h.
    parallelFor(
        n,
        [&](std::size_t b, std::size_t e) {
            for (std::size_t i = b; i < e; ++i) {
                d[i] = h * lookup(velocity, placed[i] + 0.5 * h * velocity[i]);
            }
        },
        kChunk);
    for (int s = 0; s < squarings; ++s) {
        parallelFor(
            n,
            [&](std::size_t b, std::size_t e) {
                for (std::size_t i = b; i < e; ++i) {
                    next[i] = d[i] + lookup(d, placed[i] + d[i]);
                }
            },
            kChunk);
        d.swap(next);
    }
    for (std::size_t i = 0; i < n; ++i) {
        moved[i] = placed[i] + d[i];
    }
    return squarings;
}

void latticeAxes(const ForwardGrid& grid, std::vector<double>& xs, std::vector<double>& ys)
{
    const std::size_t nx = static_cast<std::size_t>(grid.cols) + 1;
    const std::size_t ny = static_cast<std::size_t>(grid.rows) + 1;
    xs.resize(nx);
    ys.resize(ny);
    for (std::size_t i = 0; i < nx; ++i) {
        xs[i] = grid.rest[i].x;
    }
    for (std::size_t j = 0; j < ny; ++j) {
        ys[j] = grid.rest[j * nx].y;
    }
}

namespace {

// The flow of `terms` from the placed lattice vertices into `moved`: the velocity there, then flowOnLattice.
void flowPlacedLattice(std::span<const double> xs, std::span<const double> ys, const Placement& placement,
                       std::span<const Vec2> placed, const FlowTerms& terms, std::vector<Vec2>& moved)
{
    std::vector<Vec2> velocity(placed.size());
    evaluateFieldFast(placed, terms.pairs, terms.frames, velocity);
    for (std::size_t i = 0; i < velocity.size(); ++i) {
        velocity[i] -= placed[i];
    }
    moved.resize(placed.size());
    flowOnLattice(xs, ys, placement, placed, velocity, moved);
}

// The displacement phi(x) - x at the lattice's vertices for one frame's pairs.
void flowDisplacement(std::span<const double> xs, std::span<const double> ys, const Placement& placement,
                      std::span<const Vec2> placed, const std::vector<SimplexPair>& pairs, std::vector<Vec2>& d)
{
    flowPlacedLattice(xs, ys, placement, placed, flowTerms(pairs), d);
    for (std::size_t i = 0; i < d.size(); ++i) {
        d[i] -= placed[i];
    }
}

} // namespace

FlowTerms moveGridByFlow(ForwardGrid& grid, const Placement& placement, const std::vector<SimplexPair>& pairs)
{
    std::vector<Vec2> placed(grid.rest.size());
    const Similarity toCanvas = placement.forward();
    for (std::size_t i = 0; i < placed.size(); ++i) {
        placed[i] = toCanvas.apply(grid.rest[i]);
    }
    FlowTerms terms = flowTerms(pairs);
    std::vector<double> xs, ys;
    latticeAxes(grid, xs, ys);
    flowPlacedLattice(xs, ys, placement, placed, terms, grid.moved);
    return terms;
}

namespace {

// Marks the intervals of one axis where bilinear lookups of d would miss by more than tol: the second divided
// difference of d along the axis at line i, times h^2 / 8 for each interval beside it. `at(line, other)` is the
// vertex index; only intervals inside [lo, hi] count.
template <typename Index>
void markBends(std::span<const double> lines, std::size_t others, const std::vector<Vec2>& d, Index at, double lo,
               double hi, double tol, double minSpacing, std::vector<char>& split)
{
    for (std::size_t i = 1; i + 1 < lines.size(); ++i) {
        const double h0 = lines[i] - lines[i - 1];
        const double h1 = lines[i + 1] - lines[i];
        const bool in0 = lines[i - 1] >= lo && lines[i] <= hi && h0 > 2.0 * minSpacing && !split[i - 1];
        const bool in1 = lines[i] >= lo && lines[i + 1] <= hi && h1 > 2.0 * minSpacing && !split[i];
        if (!in0 && !in1) {
            continue;
        }
        double worst = 0.0;
        for (std::size_t o = 0; o < others; ++o) {
            const Vec2 s1 = (d[at(i + 1, o)] - d[at(i, o)]) / h1;
            const Vec2 s0 = (d[at(i, o)] - d[at(i - 1, o)]) / h0;
            worst = std::max(worst, glm::length(s1 - s0) * 2.0 / (h0 + h1));
        }
        if (in0 && h0 * h0 / 8.0 * worst > tol) {
            split[i - 1] = 1;
        }
        if (in1 && h1 * h1 / 8.0 * worst > tol) {
            split[i] = 1;
        }
    }
}

// Where the flow shears a cell so hard that one of its straight-edged triangles flips (the exact flow keeps its
// orientation; a bent sliver's three corners need not), both of the cell's intervals are split, down to
// minSpacing: smaller cells bend less.
void markFolds(std::span<const double> xs, std::span<const double> ys, std::span<const Vec2> placed,
               const std::vector<Vec2>& d, double minSpacing, std::vector<char>& splitX, std::vector<char>& splitY)
{
    const std::size_t nx = xs.size();
    for (std::size_t j = 0; j + 1 < ys.size(); ++j) {
        for (std::size_t i = 0; i + 1 < nx; ++i) {
            const std::size_t a = j * nx + i, b = a + 1, c = a + nx + 1, e = a + nx;
            const Vec2 ma = placed[a] + d[a], mb = placed[b] + d[b], mc = placed[c] + d[c], me = placed[e] + d[e];
            const double r1 = signedArea2(placed[a], placed[b], placed[c]);
            const double r2 = signedArea2(placed[a], placed[c], placed[e]);
            if (r1 * signedArea2(ma, mb, mc) > 0.0 && r2 * signedArea2(ma, mc, me) > 0.0) {
                continue;
            }
            if (xs[i + 1] - xs[i] > 2.0 * minSpacing) {
                splitX[i] = 1;
            }
            if (ys[j + 1] - ys[j] > 2.0 * minSpacing) {
                splitY[j] = 1;
            }
        }
    }
}

std::vector<double> splitLines(std::span<const double> lines, const std::vector<char>& split)
{
    std::vector<double> out;
    out.reserve(lines.size() * 2);
    for (std::size_t i = 0; i < lines.size(); ++i) {
        out.push_back(lines[i]);
        if (i + 1 < lines.size() && split[i]) {
            out.push_back(0.5 * (lines[i] + lines[i + 1]));
        }
    }
    return out;
}

} // namespace

ForwardGrid makeFlowLattice(int imageW, int imageH, int canvasW, int canvasH, const Placement& placement,
                            const GridOptions& options, int marginLevel,
                            const std::vector<std::vector<SimplexPair>>& pairSets)
{
    GridOptions uniform = options;
    uniform.kind = GridKind::Uniform;
    ForwardGrid grid = makeGridLattice(imageW, imageH, canvasW, canvasH, placement, uniform, marginLevel);
    // The canvas seen from the image, plus a few cells: refining beyond it changes nothing anyone sees.
    const ImageBox seen = canvasPreimage(canvasW, canvasH, placement);
    const double pad = 4.0 * options.spacing;
    const double tol = 0.25 * options.tolerance;
    const double minSpacing = options.spacing / 8.0;
    const Similarity toCanvas = placement.forward();
    std::vector<double> xs, ys;
    std::vector<Vec2> placed, d;
    for (int round = 0; round < kFlowRefineRounds; ++round) {
        latticeAxes(grid, xs, ys);
        placed.resize(grid.rest.size());
        for (std::size_t i = 0; i < placed.size(); ++i) {
            placed[i] = toCanvas.apply(grid.rest[i]);
        }
        std::vector<char> splitX(xs.size() - 1, 0), splitY(ys.size() - 1, 0);
        const std::size_t nx = xs.size();
        for (const std::vector<SimplexPair>& pairs : pairSets) {
            flowDisplacement(xs, ys, placement, placed, pairs, d);
            markBends(
                xs, ys.size(), d, [nx](std::size_t i, std::size_t j) { return j * nx + i; }, seen.minX - pad,
                seen.maxX + pad, tol, minSpacing, splitX);
            markBends(
                ys, nx, d, [nx](std::size_t j, std::size_t i) { return j * nx + i; }, seen.minY - pad, seen.maxY + pad,
                tol, minSpacing, splitY);
            markFolds(xs, ys, placed, d, minSpacing / 4.0, splitX, splitY);
        }
        const bool any = std::any_of(splitX.begin(), splitX.end(), [](char c) { return c != 0; }) ||
                         std::any_of(splitY.begin(), splitY.end(), [](char c) { return c != 0; });
        if (!any) {
            break;
        }
        grid = makeRectilinearLattice(splitLines(xs, splitX), splitLines(ys, splitY), imageW, imageH);
    }
    return grid;
}

Vec2 integrateFlowRk4(const VelocityField& v, Vec2 x, int steps)
{
    const double h = 1.0 / steps;
    for (int i = 0; i < steps; ++i) {
        const Vec2 k1 = v(x);
        const Vec2 k2 = v(x + 0.5 * h * k1);
        const Vec2 k3 = v(x + 0.5 * h * k2);
        const Vec2 k4 = v(x + h * k3);
        x += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    return x;
}

} // namespace simplicia
