#include "viscache/util/distribution.h"

#include <algorithm>

#include "viscache/util/sampling.h"

namespace viscache {

Distribution1D::Distribution1D(const float* f, size_t n) : m_func(std::max<size_t>(n, 1), 0.0f) {
    for (size_t i = 0; i < n; ++i) m_func[i] = f[i] > 0 ? f[i] : 0.0f;  // also maps NaN to 0
    size_t count = m_func.size();
    // Accumulate in double: environment maps have millions of pieces and a float running sum
    // would stall, leaving the last pieces with (nearly) zero probability.
    std::vector<double> sums(count + 1, 0.0);
    for (size_t i = 0; i < count; ++i) sums[i + 1] = sums[i] + double(m_func[i]);
    double total = sums[count];
    m_uniform = !(total > 0) || !std::isfinite(total);
    m_funcInt = m_uniform ? 0.0f : float(total / double(count));
    m_cdf.resize(count + 1);
    for (size_t i = 0; i <= count; ++i)
        m_cdf[i] = m_uniform ? float(double(i) / double(count)) : float(sums[i] / total);
    m_cdf[count] = 1.0f;
}

size_t Distribution1D::findPiece(float u) const {
    // The last index whose cdf is <= u; empty pieces share their cdf with the next piece, so
    // they are skipped (the search lands on the last of equal entries).
    size_t i;
    if (count() <= kCountedPieces) {
        // What upper_bound finds, counted without branches: a scene's few lights and a
        // light's few triangles are chosen at random, and each step of a binary search over
        // them is a coin flip for the branch predictor. The cdf is sorted, so the entries
        // that u is not below are a prefix (all of them for a NaN u, as upper_bound says).
        i = 0;
        for (size_t k = 0; k < count(); ++k) i += size_t(!(u < m_cdf[k]));
    } else {
        i = size_t(std::upper_bound(m_cdf.begin(), m_cdf.end() - 1, u) - m_cdf.begin());
    }
    return std::min(i == 0 ? 0 : i - 1, count() - 1);
}

float Distribution1D::sampleContinuous(float u, float* pdf, size_t* offset) const {
    size_t i = findPiece(u);
    if (offset) *offset = i;
    float width = m_cdf[i + 1] - m_cdf[i];
    float du = width > 0 ? (u - m_cdf[i]) / width : 0.0f;
    du = clamp(du, 0.0f, 1.0f);
    if (pdf) *pdf = weight(i) / weightIntegral();
    return std::min((float(i) + du) / float(count()), kOneMinusEpsilon);
}

size_t Distribution1D::sampleDiscrete(float u, float* pmf, float* uRemapped) const {
    size_t i = findPiece(u);
    if (pmf) *pmf = discretePmf(i);
    if (uRemapped) {
        float width = m_cdf[i + 1] - m_cdf[i];
        float r = width > 0 ? (u - m_cdf[i]) / width : 0.0f;
        *uRemapped = clamp(r, 0.0f, kOneMinusEpsilon);
    }
    return i;
}

float Distribution1D::discretePmf(size_t i) const {
    if (i >= count()) return 0.0f;
    return weight(i) / (weightIntegral() * float(count()));
}

float Distribution1D::pdf(float x) const {
    if (!(x >= 0.0f && x < 1.0f)) return 0.0f;
    size_t i = std::min(size_t(x * float(count())), count() - 1);
    return weight(i) / weightIntegral();
}

namespace {
std::vector<float> rowIntegrals(const std::vector<Distribution1D>& rows) {
    std::vector<float> v;
    v.reserve(rows.size());
    for (const auto& r : rows) v.push_back(r.integral());
    return v;
}
std::vector<Distribution1D> makeRows(const float* f, size_t nu, size_t nv) {
    std::vector<Distribution1D> rows;
    rows.reserve(std::max<size_t>(nv, 1));
    for (size_t v = 0; v < nv; ++v) rows.emplace_back(f + v * nu, nu);
    if (rows.empty()) rows.emplace_back(nullptr, 0);
    return rows;
}
}  // namespace

Distribution2D::Distribution2D(const float* f, size_t nu, size_t nv)
    : m_conditional(makeRows(f, nu, nv)), m_marginal(rowIntegrals(m_conditional)) {}

Vec2 Distribution2D::sampleContinuous(Vec2 u, float* pdf) const {
    float pdfV = 0, pdfU = 0;
    size_t v = 0;
    float y = m_marginal.sampleContinuous(u.y, &pdfV, &v);
    float x = m_conditional[v].sampleContinuous(u.x, &pdfU);
    if (pdf) *pdf = pdfU * pdfV;
    return {x, y};
}

float Distribution2D::pdf(Vec2 p) const {
    float pv = m_marginal.pdf(p.y);
    if (pv == 0) return 0.0f;
    size_t v = std::min(size_t(p.y * float(m_conditional.size())), m_conditional.size() - 1);
    return pv * m_conditional[v].pdf(p.x);
}

}  // namespace viscache
