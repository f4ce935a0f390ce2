// The exact predicates with floating-point contraction forced on. tests/CMakeLists.txt compiles this file (and only
// this file) with -ffp-contract=fast, plus -mfma when the compiler takes it and the build machine has FMA (then
// LOCO_TEST_EXPECT_FMA is defined), so the compiler may fuse any a*b+c of the inlined predicate code into one FMA.
// Everything is checked against an independent reference: exact big-integer arithmetic on the dyadic values of the
// doubles (no floating-point operation that contraction could change). Checked: the error-free transformations and
// expansion arithmetic on adversarial operands, and every stage of orient2d / orient3d / incircle / insphere (each
// filter whenever it decides, each exact stage always, the public predicate) on near-degenerate inputs swept ulp by
// ulp through the filters' error bounds, including inputs whose differences are not doubles (general stages).
// First of all: that contraction really happens here, in a canary and inside loco's own filter code.
#include <loco/core/rng.hpp>
#include <loco/geometry/predicates.hpp>
#include <support/test_support.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace {

using namespace loco::geometry;

// ---- exact reference: signed big integers (32-bit limbs) and dyadic numbers m * 2^e ------------------------------
struct big {
    bool neg = false;
    std::vector<std::uint32_t> mag;  // little-endian, no leading zero limbs; zero = empty
};
void trim(big& a) {
    while (!a.mag.empty() && a.mag.back() == 0) a.mag.pop_back();
    if (a.mag.empty()) a.neg = false;
}
int cmp_mag(const big& a, const big& b) {
    if (a.mag.size() != b.mag.size()) return a.mag.size() < b.mag.size() ? -1 : 1;
    for (std::size_t i = a.mag.size(); i-- > 0;)
        if (a.mag[i] != b.mag[i]) return a.mag[i] < b.mag[i] ? -1 : 1;
    return 0;
}
big add_mag(const big& a, const big& b) {  // |a| + |b|
    big r;
    const std::size_t n = std::max(a.mag.size(), b.mag.size());
    r.mag.resize(n + 1);
    std::uint64_t carry = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const std::uint64_t t = (i < a.mag.size() ? a.mag[i] : 0u) + std::uint64_t{i < b.mag.size() ? b.mag[i] : 0u} + carry;
        r.mag[i] = static_cast<std::uint32_t>(t);
        carry = t >> 32;
    }
    r.mag[n] = static_cast<std::uint32_t>(carry);
    trim(r);
    return r;
}
big sub_mag(const big& a, const big& b) {  // |a| - |b|, |a| >= |b|
    big r;
    r.mag.resize(a.mag.size());
    std::int64_t borrow = 0;
    for (std::size_t i = 0; i < a.mag.size(); ++i) {
        std::int64_t t = static_cast<std::int64_t>(a.mag[i]) - (i < b.mag.size() ? b.mag[i] : 0) - borrow;
        borrow = t < 0 ? 1 : 0;
        if (t < 0) t += std::int64_t{1} << 32;
        r.mag[i] = static_cast<std::uint32_t>(t);
    }
    trim(r);
    return r;
}
big operator+(const big& a, const big& b) {
    if (a.neg == b.neg) {
        big r = add_mag(a, b);
        r.neg = a.neg && !r.mag.empty();
        return r;
    }
    const int c = cmp_mag(a, b);
    if (c == 0) return big{};
    big r = c > 0 ? sub_mag(a, b) : sub_mag(b, a);
    r.neg = c > 0 ? a.neg : b.neg;
    return r;
}
big operator-(const big& a) {
    big r = a;
    if (!r.mag.empty()) r.neg = !r.neg;
    return r;
}
big operator*(const big& a, const big& b) {
    big r;
    if (a.mag.empty() || b.mag.empty()) return r;
    r.mag.assign(a.mag.size() + b.mag.size(), 0u);
    for (std::size_t i = 0; i < a.mag.size(); ++i) {
        std::uint64_t carry = 0;
        for (std::size_t j = 0; j < b.mag.size(); ++j) {
            const std::uint64_t t = std::uint64_t{a.mag[i]} * b.mag[j] + r.mag[i + j] + carry;
            r.mag[i + j] = static_cast<std::uint32_t>(t);
            carry = t >> 32;
        }
        r.mag[i + b.mag.size()] = static_cast<std::uint32_t>(carry);
    }
    r.neg = a.neg != b.neg;
    trim(r);
    return r;
}
big shl(const big& a, int bits) {  // a * 2^bits, bits >= 0
    if (a.mag.empty()) return a;
    big r;
    r.neg = a.neg;
    const std::size_t limbs = static_cast<std::size_t>(bits / 32);
    const int rem = bits % 32;
    r.mag.assign(limbs, 0u);
    std::uint32_t carry = 0;
    for (const std::uint32_t w : a.mag) {
        r.mag.push_back(rem == 0 ? w : static_cast<std::uint32_t>((w << rem) | carry));
        carry = rem == 0 ? 0u : w >> (32 - rem);
    }
    r.mag.push_back(carry);
    trim(r);
    return r;
}
int sign(const big& a) { return a.mag.empty() ? 0 : (a.neg ? -1 : 1); }

struct dy {  // m * 2^e, exactly
    big m;
    int e = 0;
};
dy to_dy(double x) {
    REQUIRE(std::isfinite(x));
    std::uint64_t bits;
    std::memcpy(&bits, &x, sizeof bits);
    const int biased = static_cast<int>((bits >> 52) & 0x7ffu);
    std::uint64_t sig = bits & ((std::uint64_t{1} << 52) - 1);
    int e = -1074;
    if (biased != 0) {
        sig |= std::uint64_t{1} << 52;
        e = biased - 1075;
    }
    dy r;
    r.e = e;
    r.m.mag = {static_cast<std::uint32_t>(sig), static_cast<std::uint32_t>(sig >> 32)};
    r.m.neg = (bits >> 63) != 0;
    trim(r.m);
    return r;
}
dy operator+(const dy& a, const dy& b) {
    if (sign(a.m) == 0) return b;
    if (sign(b.m) == 0) return a;
    const int e = std::min(a.e, b.e);
    return dy{shl(a.m, a.e - e) + shl(b.m, b.e - e), e};
}
dy operator-(const dy& a) { return dy{-a.m, a.e}; }
dy operator-(const dy& a, const dy& b) { return a + (-b); }
dy operator*(const dy& a, const dy& b) { return dy{a.m * b.m, a.e + b.e}; }
int sign(const dy& a) { return sign(a.m); }
bool equal(const dy& a, const dy& b) { return sign(a - b) == 0; }

// Determinant of an n x n matrix (n <= 4) by cofactor expansion along the first row.
dy det(const std::vector<std::vector<dy>>& m) {
    const std::size_t n = m.size();
    if (n == 1) return m[0][0];
    dy acc;
    for (std::size_t j = 0; j < n; ++j) {
        std::vector<std::vector<dy>> minor;
        for (std::size_t i = 1; i < n; ++i) {
            std::vector<dy> row;
            for (std::size_t k = 0; k < n; ++k)
                if (k != j) row.push_back(m[i][k]);
            minor.push_back(row);
        }
        const dy t = m[0][j] * det(minor);
        acc = (j % 2 == 0) ? acc + t : acc - t;
    }
    return acc;
}
// loco's sign conventions (predicates.hpp), from the exact values.
int orient2d_ref(const double* a, const double* b, const double* c) {
    return sign(det({{to_dy(b[0]) - to_dy(a[0]), to_dy(b[1]) - to_dy(a[1])},
                     {to_dy(c[0]) - to_dy(a[0]), to_dy(c[1]) - to_dy(a[1])}}));
}
int orient3d_ref(const double* a, const double* b, const double* c, const double* d) {
    std::vector<std::vector<dy>> m;
    for (const double* p : {b, c, d})
        m.push_back({to_dy(p[0]) - to_dy(a[0]), to_dy(p[1]) - to_dy(a[1]), to_dy(p[2]) - to_dy(a[2])});
    return sign(det(m));
}
// > 0 iff d inside the circle through counter-clockwise a, b, c: det of rows (p - d, |p - d|^2).
int incircle_ref(const double* a, const double* b, const double* c, const double* d) {
    std::vector<std::vector<dy>> m;
    for (const double* p : {a, b, c}) {
        const dy x = to_dy(p[0]) - to_dy(d[0]), y = to_dy(p[1]) - to_dy(d[1]);
        m.push_back({x, y, x * x + y * y});
    }
    return sign(det(m));
}
// > 0 iff e inside the sphere through a, b, c, d with orient3d(a, b, c, d) > 0: -det of rows (p - e, |p - e|^2)
// (rows p - e with orient3d > 0 have a negative 3x3 determinant; checked on a unit example below).
int insphere_ref(const double* a, const double* b, const double* c, const double* d, const double* e) {
    std::vector<std::vector<dy>> m;
    for (const double* p : {a, b, c, d}) {
        const dy x = to_dy(p[0]) - to_dy(e[0]), y = to_dy(p[1]) - to_dy(e[1]), z = to_dy(p[2]) - to_dy(e[2]);
        m.push_back({x, y, z, x * x + y * y + z * z});
    }
    return -sign(det(m));
}
int sgn(double v) { return (v > 0) - (v < 0); }
dy sum_dy(const double* e, int n) {
    dy s;
    for (int i = 0; i < n; ++i) s = s + to_dy(e[i]);
    return s;
}
// The sign-carrying property expansion_sign relies on: the largest component is larger than the rest together.
bool top_dominates(const double* e, int n) {
    const dy rest = sum_dy(e, n - 1);
    const dy top = to_dy(std::fabs(e[n - 1]));
    const dy arest = sign(rest) < 0 ? -rest : rest;
    return sign(top - arest) > 0 || (n == 1);
}

// A random double with a random exponent in [lo, hi] and a random 53-bit significand, random sign.
double random_double(loco::splitmix64& rng, int lo, int hi) {
    const double m = 1.0 + static_cast<double>(rng.next() >> 12) * 0x1p-52;
    const int e = lo + static_cast<int>(rng.below(static_cast<std::uint64_t>(hi - lo + 1)));
    return (rng.next() & 1u ? -1.0 : 1.0) * std::ldexp(m, e);
}
// Adversarial operands for the product: significands 1 + k 2^-52 and 2 - k 2^-52 (a b at a rounding tie or just off
// it), and halves/powers of two.
double edgy_double(loco::splitmix64& rng) {
    const double k = static_cast<double>(rng.below(4096));
    const int e = static_cast<int>(rng.below(61)) - 30;
    double m = 1.0;
    switch (rng.below(4)) {
        case 0: m = 1.0 + k * 0x1p-52; break;
        case 1: m = 2.0 - (k + 1.0) * 0x1p-52; break;
        case 2: m = 1.0 + 0x1p-26 + k * 0x1p-52; break;
        default: m = 1.5 - k * 0x1p-52; break;
    }
    return (rng.next() & 1u ? -1.0 : 1.0) * std::ldexp(m, e);
}
double step_ulps(double x, int k) {
    for (int i = 0; i < k; ++i) x = std::nextafter(x, std::numeric_limits<double>::infinity());
    for (int i = 0; i < -k; ++i) x = std::nextafter(x, -std::numeric_limits<double>::infinity());
    return x;
}

#if defined(__GNUC__)
__attribute__((noinline))
#endif
double canary_multiply_add(double a, double b, double c) {
    return a * b + c;  // contracted: fma, one rounding
}

}  // namespace

TEST_CASE("predicates (contracted): contraction is really on in this translation unit, also inside loco's filters") {
    volatile double va = 1.0 + 0x1p-30, vb = 1.0 - 0x1p-30, vc = -1.0;
    // a b = 1 - 2^-60: rounded separately, a b + c = 0; fused, -2^-60.
    const double r = canary_multiply_add(va, vb, vc);
    const bool fused = r != 0.0;
    MESSAGE("a*b+c canary: " << std::string(fused ? "fused (FMA contraction active)" : "separately rounded"));
    // Without contraction insphere_filter and insphere_filter_semi round exactly the same operations in the same order,
    // so their determinants agree bit for bit; contraction fuses different subsets of them (the full filter's products
    // also feed the permanent, the semi-static one's only feed the sums), so they differ on some inputs.
    loco::splitmix64 rng(loco_test::logged_seed(0xfc0a, "contracted: filter determinants"));
    int differ = 0;
    for (int t = 0; t < 2000; ++t) {
        double p[5][3];
        for (auto& q : p)
            for (double& x : q) x = rng.uniform(-1.0, 1.0);
        double d1 = 0, d2 = 0;
        detail::insphere_filter(p[0], p[1], p[2], p[3], p[4], d1);
        detail::insphere_filter_semi(p[0], p[1], p[2], p[3], p[4], d2);
        differ += d1 != d2 ? 1 : 0;
    }
    MESSAGE("insphere_filter vs insphere_filter_semi determinant differ on " << differ << " of 2000 inputs");
#if defined(LOCO_TEST_EXPECT_FMA)
    CHECK(fused);
    CHECK(differ > 0);
#else
    MESSAGE("built without -mfma (compiler or CPU without FMA): contraction may be a no-op here");
#endif
}

TEST_CASE("predicates (contracted): error-free transformations and expansion arithmetic stay exact") {
    loco::splitmix64 rng(loco_test::logged_seed(0xfc0b, "contracted: error-free transformations"));
    for (int t = 0; t < 3000; ++t) {
        const double a = t % 2 ? edgy_double(rng) : random_double(rng, -80, 80);
        const double b = t % 3 ? edgy_double(rng) : random_double(rng, -80, 80);
        double x, y;
        detail::two_product(a, b, x, y);
        volatile double rounded = a * b;  // nothing to fuse with: one rounded multiplication
        REQUIRE(x == rounded);
        REQUIRE(equal(to_dy(x) + to_dy(y), to_dy(a) * to_dy(b)));
        const double c = random_double(rng, -80, 80);
        detail::two_sum(a, c, x, y);
        volatile double s = a + c;
        REQUIRE(x == s);
        REQUIRE(equal(to_dy(x) + to_dy(y), to_dy(a) + to_dy(c)));
        detail::two_diff(a, c, x, y);
        volatile double dd = a - c;
        REQUIRE(x == dd);
        REQUIRE(equal(to_dy(x) + to_dy(y), to_dy(a) - to_dy(c)));
        const bool a_larger = std::fabs(a) >= std::fabs(c);
        const double larger = a_larger ? a : c, smaller = a_larger ? c : a;
        detail::fast_two_sum(larger, smaller, x, y);
        REQUIRE(equal(to_dy(x) + to_dy(y), to_dy(larger) + to_dy(smaller)));
    }
    // Expansions: e built from products (two_product outputs summed), scaled by and multiplied with adversarial values
    // (the product of expansion_scale feeds two_sum / fast_two_sum: the pattern contraction could break).
    for (int t = 0; t < 600; ++t) {
        double e[16], f[16], h[64], g[64];
        int en = 1, fn = 1;
        e[0] = 0.0;
        f[0] = 0.0;
        for (int i = 0; i < 4; ++i) {
            double x, y, tmp[18];
            detail::two_product(edgy_double(rng), random_double(rng, -40, 40), x, y);
            const double pr[2] = {y, x};
            const int pn = detail::expansion_sum(en, e, 2, pr, tmp);
            for (int k = 0; k < pn; ++k) e[k] = tmp[k];
            en = pn;
            detail::two_product(random_double(rng, -60, 60), edgy_double(rng), x, y);
            const double pf[2] = {y, x};
            const int qn = detail::expansion_sum(fn, f, 2, pf, tmp);
            for (int k = 0; k < qn; ++k) f[k] = tmp[k];
            fn = qn;
        }
        REQUIRE(en <= 8);
        REQUIRE(fn <= 8);
        const double b = t % 2 ? edgy_double(rng) : random_double(rng, -60, 60);
        const int hn = detail::expansion_scale(en, e, b, h);
        REQUIRE(equal(sum_dy(h, hn), sum_dy(e, en) * to_dy(b)));
        REQUIRE(detail::expansion_sign(hn, h) == sign(sum_dy(h, hn)));
        REQUIRE(top_dominates(h, hn));
        const int gn = detail::expansion_sum(hn, h, fn, f, g);
        REQUIRE(equal(sum_dy(g, gn), sum_dy(h, hn) + sum_dy(f, fn)));
        REQUIRE(detail::expansion_sign(gn, g) == sign(sum_dy(g, gn)));
        REQUIRE(top_dominates(g, gn));
        detail::xp<8> xe, xf;
        for (int k = 0; k < en; ++k) xe.c[k] = e[k];
        for (int k = 0; k < fn; ++k) xf.c[k] = f[k];
        xe.n = en;
        xf.n = fn;
        const auto xm = xe * xf;
        REQUIRE(equal(sum_dy(xm.c, xm.n), sum_dy(e, en) * sum_dy(f, fn)));
        REQUIRE(detail::sign(xm) == sign(sum_dy(e, en)) * sign(sum_dy(f, fn)));
    }
}

TEST_CASE("predicates (contracted): every stage against exact arithmetic, swept ulp by ulp through the filter bounds") {
    loco::splitmix64 rng(loco_test::logged_seed(0xfc0c, "contracted: stages at the filter bounds"));
    {  // sign convention of the references
        const double a[3] = {0, 0, 0}, b[3] = {1, 0, 0}, c[3] = {0, 1, 0}, d[3] = {0, 0, 1}, e[3] = {0.2, 0.2, 0.2};
        REQUIRE(orient3d_ref(a, b, c, d) == 1);
        REQUIRE(insphere_ref(a, b, c, d, e) == 1);
        REQUIRE(insphere(a, b, c, d, e) == 1);
        const double f[3] = {2, 2, 2};
        REQUIRE(insphere_ref(a, b, c, d, f) == -1);
    }
    int o2_near = 0, o2_undecided = 0, o3_near = 0, o3_undecided = 0, ic_undecided = 0, ic_decided = 0;
    int is_near = 0, is_undecided = 0, is_general = 0, cases = 0;
    constexpr int k_sweep = 24;  // ulps either side of the (rounded) degenerate position
    for (int t = 0; t < 200; ++t) {
        // Scale and translation vary per configuration; odd t put one coordinate at a tiny magnitude so that the
        // fixed-point frame does not fit and differences are not doubles (general expansion stages).
        const double scale = std::ldexp(1.0, static_cast<int>(rng.below(41)) - 20);
        const double shift = t % 4 == 2 ? std::ldexp(1.0, 30) * scale : 0.0;
        const bool wide = t % 2 == 1;
        // orient2d: c on the line through a, b (rounded), swept along y.
        {
            double a[2] = {rng.uniform(-1.0, 1.0) * scale + shift, rng.uniform(-1.0, 1.0) * scale};
            const double b[2] = {rng.uniform(-1.0, 1.0) * scale + shift, rng.uniform(-1.0, 1.0) * scale};
            if (wide) a[1] = 0x1p-70 * scale;
            const double s = rng.uniform(-2.0, 2.0);
            const double c0[2] = {a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1])};
            for (int k = -k_sweep; k <= k_sweep; ++k) {
                const double c[2] = {c0[0], step_ulps(c0[1], k)};
                const int ref = orient2d_ref(a, b, c);
                double det = 0, bound = 0;
                if (detail::orient2d_filter(a, b, c, det, &bound)) {
                    REQUIRE(sgn(det) == ref);
                    o2_near += std::fabs(det) < 4 * bound ? 1 : 0;
                } else {
                    ++o2_undecided;
                }
                REQUIRE(detail::orient2d_exact(a, b, c) == ref);
                REQUIRE(orient2d(a, b, c) == ref);
            }
        }
        // orient3d: d on the plane through a, b, c (rounded), swept along z.
        {
            double a[3], b[3], c[3];
            for (double* p : {a, b, c})
                for (int k = 0; k < 3; ++k) p[k] = rng.uniform(-1.0, 1.0) * scale + (k == 0 ? shift : 0.0);
            if (wide) b[2] = 0x1p-75 * scale;
            const double s = rng.uniform(-1.0, 2.0), u = rng.uniform(-1.0, 2.0);
            double d0[3];
            for (int k = 0; k < 3; ++k) d0[k] = a[k] + s * (b[k] - a[k]) + u * (c[k] - a[k]);
            for (int k = -k_sweep; k <= k_sweep; ++k) {
                const double d[3] = {d0[0], d0[1], step_ulps(d0[2], k)};
                const int ref = orient3d_ref(a, b, c, d);
                double det = 0, bound = 0;
                if (detail::orient3d_filter_shewchuk(b, a, c, d, det, &bound)) {  // Shewchuk's sign = -loco's
                    REQUIRE(sgn(det) == ref);
                    o3_near += std::fabs(det) < 4 * bound ? 1 : 0;
                } else {
                    ++o3_undecided;
                }
                REQUIRE(detail::orient3d_exact_shewchuk(b, a, c, d) == ref);
                if (detail::orient3d_zero_column(a, b, c, d)) REQUIRE(ref == 0);
#if defined(LOCO_GEOMETRY_FIXED_STAGE)
                bool ok = false;
                const int fs = detail::orient3d_fixed_shewchuk(b, a, c, d, ok);
                if (ok) REQUIRE(fs == ref);
#endif
                REQUIRE(orient3d(a, b, c, d) == ref);
            }
        }
        // incircle: four points on a circle (rounded), counter-clockwise, the query swept radially (along x).
        {
            const double cx = rng.uniform(-1.0, 1.0) * scale + shift, cy = rng.uniform(-1.0, 1.0) * scale;
            const double r = rng.uniform(0.5, 1.0) * scale;
            double ang[4];
            for (double& g : ang) g = rng.uniform(0.0, 6.283185307179586);
            for (int i = 1; i < 3; ++i)  // a, b, c in increasing angle: counter-clockwise
                for (int j = i; j > 0 && ang[j] < ang[j - 1]; --j) std::swap(ang[j], ang[j - 1]);
            double p[4][2];
            for (int i = 0; i < 4; ++i) p[i][0] = cx + r * std::cos(ang[i]), p[i][1] = cy + r * std::sin(ang[i]);
            if (wide) p[1][1] = 0x1p-72 * scale;
            if (orient2d_ref(p[0], p[1], p[2]) <= 0) continue;
            for (int k = -k_sweep; k <= k_sweep; ++k) {
                const double q[2] = {step_ulps(p[3][0], k), p[3][1]};
                const int ref = incircle_ref(p[0], p[1], p[2], q);
                double det = 0;
                if (detail::incircle_filter(p[0], p[1], p[2], q, det)) {
                    REQUIRE(sgn(det) == ref);
                    ++ic_decided;
                } else {
                    ++ic_undecided;
                }
                REQUIRE(detail::incircle_exact(p[0], p[1], p[2], q) == ref);
                REQUIRE(incircle(p[0], p[1], p[2], q) == ref);
            }
        }
        // insphere: five points on a sphere (rounded), a, b, c, d positively oriented, e swept along x.
        {
            const double cx = rng.uniform(-1.0, 1.0) * scale + shift, cy = rng.uniform(-1.0, 1.0) * scale,
                         cz = rng.uniform(-1.0, 1.0) * scale;
            const double r = rng.uniform(0.5, 1.0) * scale;
            double p[5][3];
            for (auto& q : p) {
                double v[3], n2 = 0;
                do {
                    n2 = 0;
                    for (double& x : v) x = rng.uniform(-1.0, 1.0), n2 += x * x;
                } while (n2 < 0.05 || n2 > 1.0);
                const double inv = r / std::sqrt(n2);
                q[0] = cx + v[0] * inv, q[1] = cy + v[1] * inv, q[2] = cz + v[2] * inv;
            }
            if (wide) p[2][2] = 0x1p-80 * scale;
            const int o = orient3d_ref(p[0], p[1], p[2], p[3]);
            if (o == 0) continue;
            if (o < 0)
                for (int k = 0; k < 3; ++k) std::swap(p[0][k], p[1][k]);
            for (int k = -k_sweep; k <= k_sweep; ++k) {
                const double e[3] = {step_ulps(p[4][0], k), p[4][1], p[4][2]};
                const int ref = insphere_ref(p[0], p[1], p[2], p[3], e);
                ++cases;
                double det = 0, permanent = 0;
                if (detail::insphere_filter(p[0], p[1], p[2], p[3], e, det, &permanent)) {
                    REQUIRE(-sgn(det) == ref);
                    is_near += std::fabs(det) < 4 * detail::k_isp_bound_a * permanent ? 1 : 0;
                } else {
                    ++is_undecided;
                }
                double det_semi = 0;
                if (detail::insphere_filter_semi(p[0], p[1], p[2], p[3], e, det_semi)) REQUIRE(-sgn(det_semi) == ref);
                int ls = 0;
                if (detail::insphere_filter_long(p[0], p[1], p[2], p[3], e, ls)) REQUIRE(-ls == ref);
                REQUIRE(-detail::insphere_exact_shewchuk(p[0], p[1], p[2], p[3], e, permanent) == ref);
#if defined(LOCO_GEOMETRY_FIXED_STAGE)
                bool ok = false;
                const int fs = detail::insphere_fixed_shewchuk(p[0], p[1], p[2], p[3], e, ok);
                if (ok) REQUIRE(-fs == ref);
                is_general += ok ? 0 : 1;
#endif
                REQUIRE(insphere(p[0], p[1], p[2], p[3], e) == ref);
            }
        }
    }
    MESSAGE("orient2d: filter decided " << o2_near << " within 4x its bound, undecided " << o2_undecided
                                        << "; orient3d: " << o3_near << " within 4x, undecided " << o3_undecided);
    MESSAGE("incircle: filter decided " << ic_decided << ", undecided " << ic_undecided << "; insphere: " << cases
                                        << " cases, " << is_near << " decided within 4x the bound, undecided "
                                        << is_undecided << ", " << is_general << " outside any fixed-point frame");
    // The sweeps straddle the bounds: the filters decide some inputs close to their bound and abstain on others.
    CHECK(o2_near > 0);
    CHECK(o2_undecided > 0);
    CHECK(o3_near > 0);
    CHECK(o3_undecided > 0);
    CHECK(ic_decided > 0);
    CHECK(ic_undecided > 0);
    CHECK(is_near > 0);
    CHECK(is_undecided > 0);
#if defined(LOCO_GEOMETRY_FIXED_STAGE)
    CHECK(is_general > 0);
#endif
}
