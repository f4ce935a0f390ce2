// Exact geometric predicates for double coordinates: orient2d, orient3d, incircle, insphere, and their symbolically
// perturbed variants (incircle_sos, insphere_sos) that never return 0 for distinct points in general enough position.
//
// Method (Shewchuk, "Adaptive precision floating-point arithmetic and fast robust geometric predicates", DCG 18, 1997):
// each predicate is first evaluated in plain double arithmetic together with a proven forward error bound (the
// "A" bounds of that paper: the sign is certain when |det| > bound * permanent). When the filter cannot decide, the
// determinant is recomputed exactly with floating-point expansions (sums of non-overlapping doubles: two_sum,
// two_product via fma, zero-eliminating expansion sum and scaling). Exact as long as no product underflows
// (coordinate differences above about 1e-75 in magnitude, or exactly zero) and nothing overflows (|x| < 1e75).
// float inputs are promoted to double (exact).
//
// Sign conventions (loco's, not Shewchuk's):
//   orient2d(a, b, c)       > 0  iff  det[b - a, c - a] > 0          (a, b, c counter-clockwise)
//   orient3d(a, b, c, d)    > 0  iff  det[b - a, c - a, d - a] > 0   (right-handed tetrahedron)
//   incircle(a, b, c, d)    > 0  iff  d strictly inside the circle through a, b, c, given orient2d(a, b, c) > 0
//   insphere(a, b, c, d, e) > 0  iff  e strictly inside the sphere through a, b, c, d, given orient3d(a, b, c, d) > 0
// Each returns -1, 0 or +1.
//
// Symbolic perturbation (Edelsbrunner-Muecke style, applied to the lifting map as in Devillers & Teillaud,
// "Perturbations for Delaunay and weighted Delaunay 3D triangulations", CGTA 44, 2011): point k's lifted coordinate
// |p|^2 is raised by eps^(N - id_k) for infinitesimal eps, so a larger id means a larger perturbation. The perturbed
// in-sphere determinant is linear in each perturbation; its first non-zero term is a signed orientation of the other
// points. A tie (cospherical / cocircular points) is therefore broken consistently for the whole triangulation, which
// is then the Delaunay triangulation of the points (no point strictly inside any circumsphere) with no flat cell.
//
// insphere has one more filter between the double filter and the costlier exact stages: the same determinant in long
// double (x87 extended precision on x86-64) with Shewchuk's bound for that precision, which settles most nearly (but
// not exactly) cospherical inputs, such as library samples with rounded coordinates. Inputs whose fixed-point
// differences are small (below 2^24: integer grids) and whose double determinant is exactly 0 skip it and go straight
// to the cheap 64/128-bit integer stage.
// When the filter cannot decide orient3d / insphere and the call's coordinates fit a common fixed-point frame (all
// within 61 binary orders of magnitude: points of comparable scale, integer grids, library samples), the sign is
// computed exactly in integer arithmetic (int64, int128 or 64-bit-limb integers, by the size of the differences)
// instead of expansions: same answer, several times cheaper on exactly cospherical / coplanar inputs.
//
// Floating-point contraction (a*b+c fused into one FMA: g++'s default -ffp-contract=fast in GNU mode, clang's
// -ffp-contract=on/fast, with FMA instructions, e.g. -march=native) does not change any result:
// - exact stages: integer arithmetic, or expansions built from +, - and std::fma only (two_product forms its rounded
//   product with an fma as well where the target has FMA), so no multiplication is left to fuse;
// - filters: every bound A holds for any evaluation in which a product is either rounded or fused into the next sum.
//   With u = epsilon / 2, a rounded difference t^ within (1 +- u) of the exact one, each term of the expanded
//   determinant a product of m of them meeting at most j roundings before the last operation (fusing only removes
//   roundings), and the last operation's exact value z having the computed sign: |z - det| <= E P with
//   E = max((1 + u')^j - (1 - u)^m, (1 + u)^m - (1 - u')^j), u' = u / (1 + u), P the permanent of the t^, which the
//   computed permanent (k' roundings of non-negative values) underestimates by at most (1 + u)^k'. So the sign is
//   certain when A >= E (1 + u)^(k' + 2); exactly (rational arithmetic): orient2d (j, m, k') = (1, 2, 2) needs
//   (3 + 12u)u, orient3d (4, 3, 5) (7 + 48u)u, incircle (4, 4, 5) (8 + 52u)u, insphere (7, 5, 9) (12 + 136u)u, all
//   below Shewchuk's A (also for long double's u, and for the semi-static bounds derived from A).
// tests/geometry/test_predicates_contracted.cpp checks this in a build with contraction forced on.
//
// Threading: pure functions. Allocation: orient2d/orient3d/incircle never allocate (stack expansions). insphere
// allocates only in its last stage (coordinates spanning more than 61 binary orders of magnitude, differences that
// are not exact doubles, and a sign the filter and the exact-difference stage cannot settle); it is an offline
// predicate (triangulation build, verify).
#ifndef LOCO_GEOMETRY_PREDICATES_HPP
#define LOCO_GEOMETRY_PREDICATES_HPP

#include <loco/core/strict_fp.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

namespace loco::geometry {

namespace detail {

// max / min of two doubles by value, with the comparisons of std::max / std::min (a < b ? b : a, b < a ? b : a; so a
// NaN second argument is dropped): g++ -O2 turns these into maxsd / minsd, but std::max's reference result into
// compares and branches, which mispredict on data like these.
inline double max_of(double a, double b) noexcept { return a < b ? b : a; }
inline double min_of(double a, double b) noexcept { return b < a ? b : a; }
inline double max_abs4(double a, double b, double c, double d) noexcept {
    return max_of(max_of(std::fabs(a), std::fabs(b)), max_of(std::fabs(c), std::fabs(d)));
}

// ---- error-free transformations -------------------------------------------------------------------------------
inline void two_sum(double a, double b, double& x, double& y) noexcept {
    x = a + b;
    const double bv = x - a, av = x - bv;
    y = (a - av) + (b - bv);
}
inline void fast_two_sum(double a, double b, double& x, double& y) noexcept {  // |a| >= |b|
    x = a + b;
    y = b - (x - a);
}
inline void two_diff(double a, double b, double& x, double& y) noexcept {
    x = a - b;
    const double bv = a - x, av = x + bv;
    y = (a - av) + (bv - b);
}
// x = fl(a b), y = a b - x exactly. Where the target has FMA instructions (so a compiler may contract a*b+c, e.g.
// g++'s default -ffp-contract=fast in GNU mode) x is formed by an fma with +0 (= fl(a b) up to the sign of a zero
// product, which no expansion depends on): no multiplication is left that could be fused into the sums that consume
// x (two_sum / fast_two_sum in expansion_scale rely on x being separately rounded). Without FMA instructions no
// contraction is possible and std::fma would be a library call, so x = a * b there.
#if defined(__FMA__) || defined(__FMA4__) || defined(__AVX2__) || \
    !(defined(__x86_64__) || defined(__i386__) || defined(_M_X64) || defined(_M_IX86))
#define LOCO_GEOMETRY_FMA_PRODUCT 1
#endif
inline void two_product(double a, double b, double& x, double& y) noexcept {
#if defined(LOCO_GEOMETRY_FMA_PRODUCT)
    x = std::fma(a, b, 0.0);
#else
    x = a * b;
#endif
    y = std::fma(a, b, -x);
}

// ---- expansions on raw buffers (components in increasing magnitude, non-overlapping, zeros eliminated) --------
// h = e + f; h has room for elen + flen components; returns the length (>= 1; the zero expansion is {0}).
// Unsigned indices: with int ones g++ 12 at -O3 infers negative index ranges on some inlined paths and reports a
// false -Warray-bounds.
inline int expansion_sum(int elen, const double* e, int flen, const double* f, double* h) noexcept {
    const std::size_t ne = static_cast<std::size_t>(elen), nf = static_cast<std::size_t>(flen);
    std::size_t i = 0, j = 0, k = 0;
    auto next = [&]() noexcept -> double {
        if (j >= nf || (i < ne && std::fabs(e[i]) < std::fabs(f[j]))) return e[i++];
        return f[j++];
    };
    if (ne + nf == 0) {
        h[0] = 0.0;
        return 1;
    }
    double q = next();
    while (i < ne || j < nf) {
        const double g = next();
        double s, t;
        two_sum(q, g, s, t);
        if (t != 0.0) h[k++] = t;
        q = s;
    }
    if (q != 0.0 || k == 0) h[k++] = q;
    return static_cast<int>(k);
}
// h = b * e; h has room for 2 * elen components.
inline int expansion_scale(int elen, const double* e, double b, double* h) noexcept {
    int k = 0;
    double q, hh;
    two_product(e[0], b, q, hh);
    if (hh != 0.0) h[k++] = hh;
    for (int i = 1; i < elen; ++i) {
        double p1, p0, s;
        two_product(e[i], b, p1, p0);
        two_sum(q, p0, s, hh);
        if (hh != 0.0) h[k++] = hh;
        fast_two_sum(p1, s, q, hh);
        if (hh != 0.0) h[k++] = hh;
    }
    if (q != 0.0 || k == 0) h[k++] = q;
    return k;
}
inline int expansion_sign(int n, const double* e) noexcept {
    for (int i = n - 1; i >= 0; --i)
        if (e[i] != 0.0) return e[i] > 0.0 ? 1 : -1;
    return 0;
}

// Fixed-capacity expansion (no allocation); capacities grow at compile time with each operation.
template <int N>
struct xp {
    double c[N];
    int n = 0;
};
inline xp<1> make_xp(double a) noexcept {
    xp<1> r;
    r.c[0] = a;
    r.n = 1;
    return r;
}
inline xp<2> diff_xp(double a, double b) noexcept {
    xp<2> r;
    double x, y;
    two_diff(a, b, x, y);
    r.n = 0;
    if (y != 0.0) r.c[r.n++] = y;
    if (x != 0.0 || r.n == 0) r.c[r.n++] = x;
    return r;
}
template <int A, int B>
xp<A + B> operator+(const xp<A>& a, const xp<B>& b) noexcept {
    xp<A + B> r;
    r.n = expansion_sum(a.n, a.c, b.n, b.c, r.c);
    return r;
}
template <int A, int B>
xp<A + B> operator-(const xp<A>& a, const xp<B>& b) noexcept {
    double nb[B];  // only the used components are negated (copying a whole xp<B> would cost B doubles)
    for (int i = 0; i < b.n; ++i) nb[i] = -b.c[i];
    xp<A + B> r;
    r.n = expansion_sum(a.n, a.c, b.n, nb, r.c);
    return r;
}
template <int A, int B>
xp<2 * A * B> operator*(const xp<A>& a, const xp<B>& b) noexcept {
    xp<2 * A * B> r;
    double buf[2 * A * B];
    double part[2 * A];
    double* acc = r.c;  // ping-pong between r.c and buf
    double* tmp = buf;
    int n = 0;
    for (int j = 0; j < b.n; ++j) {
        const int pn = expansion_scale(a.n, a.c, b.c[j], part);
        n = expansion_sum(n, acc, pn, part, tmp);
        double* t = acc;
        acc = tmp;
        tmp = t;
    }
    if (n == 0) {
        acc[0] = 0.0;
        n = 1;
    }
    if (acc != r.c)
        for (int i = 0; i < n; ++i) r.c[i] = acc[i];
    r.n = n;
    return r;
}
template <int N>
int sign(const xp<N>& e) noexcept {
    return expansion_sign(e.n, e.c);
}

// Growable expansion for the rare huge cases (allocates).
struct dxp {
    std::vector<double> c;
};
inline dxp to_dxp(const double* e, int n) { return dxp{std::vector<double>(e, e + n)}; }
template <int N>
dxp to_dxp(const xp<N>& e) {
    return to_dxp(e.c, e.n);
}
inline dxp operator+(const dxp& a, const dxp& b) {
    dxp r;
    r.c.resize(a.c.size() + b.c.size() + 1);
    r.c.resize(static_cast<std::size_t>(expansion_sum(static_cast<int>(a.c.size()), a.c.data(),
                                                      static_cast<int>(b.c.size()), b.c.data(), r.c.data())));
    return r;
}
inline dxp operator-(const dxp& a) {
    dxp r = a;
    for (double& v : r.c) v = -v;
    return r;
}
inline dxp operator-(const dxp& a, const dxp& b) { return a + (-b); }
inline dxp operator*(const dxp& a, const dxp& b) {
    dxp acc{{0.0}}, tmp;
    std::vector<double> part(2 * a.c.size() + 1);
    for (double bj : b.c) {
        const int pn = expansion_scale(static_cast<int>(a.c.size()), a.c.data(), bj, part.data());
        tmp.c.resize(acc.c.size() + static_cast<std::size_t>(pn));
        tmp.c.resize(static_cast<std::size_t>(
            expansion_sum(static_cast<int>(acc.c.size()), acc.c.data(), pn, part.data(), tmp.c.data())));
        acc.c.swap(tmp.c);
    }
    return acc;
}
inline int sign(const dxp& e) noexcept { return expansion_sign(static_cast<int>(e.c.size()), e.c.data()); }

// ---- fixed-point exact stage -------------------------------------------------------------------------------------
// Every finite double is an integer times a power of two. When the coordinates of one predicate call share a window
// of at most 61 binary orders of magnitude (the usual case: points of comparable scale, integer grids, dyadic
// samples), each is exactly m * 2^e_low with |m| < 2^61, every coordinate difference is an exact int64 (|d| < 2^62)
// and the determinant is an exact integer polynomial of those differences. It is evaluated in int64 when the
// differences are small enough that no intermediate can reach 2^63, else in 128-bit integers and fixed-width
// two's-complement integers of 64-bit limbs (sized below from |d| < 2^62). No allocation, no rounding. Needs a
// compiler with 128-bit integers (g++, clang); without them the expansion stages are used.
//
// fixed_frame: e_low = smallest exponent of a set bit over the values, checked against the largest floor(log2 |x|).
// Returns false (caller uses the expansion stages) for subnormals, a window wider than 61 bits or an exponent that
// the power-of-two scale cannot represent.
#if defined(__SIZEOF_INT128__)
#define LOCO_GEOMETRY_FIXED_STAGE 1
__extension__ typedef __int128 fixed_i128;
__extension__ typedef unsigned __int128 fixed_u128;

inline bool fixed_frame(const double* v, int n, int& e_low) noexcept {
    int lo = 1 << 20, hi = -(1 << 20);
    for (int i = 0; i < n; ++i) {
        std::uint64_t bits;
        std::memcpy(&bits, &v[i], sizeof bits);
        const int biased = static_cast<int>((bits >> 52) & 0x7ffu);
        const std::uint64_t frac = bits & ((std::uint64_t{1} << 52) - 1);
        if (biased == 0) {
            if (frac != 0) return false;  // subnormal
            continue;                     // zero fits any frame
        }
        const std::uint64_t sig = frac | (std::uint64_t{1} << 52);
        const int e = biased - 1075 + __builtin_ctzll(sig);  // exponent of the lowest set bit
        const int h = biased - 1023;                         // floor(log2 |x|)
        lo = e < lo ? e : lo;
        hi = h > hi ? h : hi;
    }
    if (hi < lo) {  // all zero
        e_low = 0;
        return true;
    }
    if (hi - lo > 60 || lo < -1000 || lo > 1000) return false;
    e_low = lo;
    return true;
}
// x * 2^-e_low as an exact integer (|x| < 2^(61 + e_low) and x a multiple of 2^e_low, by construction of the frame).
inline std::int64_t fixed_value(double x, int e_low) noexcept {
    const std::uint64_t bits = static_cast<std::uint64_t>(1023 - e_low) << 52;  // 2^-e_low, normal for |e_low| <= 1000
    double scale;
    std::memcpy(&scale, &bits, sizeof scale);
    return static_cast<std::int64_t>(x * scale);
}

// Two's-complement integers of N 64-bit limbs (little-endian), arithmetic modulo 2^(64N): exact whenever the true
// value fits in N limbs (callers size N from the input bounds).
template <int N>
struct wint {
    std::uint64_t w[N];
};
template <int N>
wint<N> wint_from(fixed_i128 v) noexcept {
    static_assert(N >= 2, "wint_from: at least two limbs");
    wint<N> r;
    const fixed_u128 u = static_cast<fixed_u128>(v);
    r.w[0] = static_cast<std::uint64_t>(u);
    r.w[1] = static_cast<std::uint64_t>(u >> 64);
    for (int i = 2; i < N; ++i) r.w[i] = v < 0 ? ~std::uint64_t{0} : 0u;
    return r;
}
template <int N>
bool wint_negative(const wint<N>& a) noexcept {
    return (a.w[N - 1] >> 63) != 0;
}
template <int N>
wint<N> wint_negate(const wint<N>& a) noexcept {
    wint<N> r;
    std::uint64_t carry = 1;
    for (int i = 0; i < N; ++i) {
        r.w[i] = ~a.w[i] + carry;
        carry = (carry != 0 && r.w[i] == 0) ? 1u : 0u;
    }
    return r;
}
template <int N>
wint<N> wint_add(const wint<N>& a, const wint<N>& b) noexcept {
    wint<N> r;
    std::uint64_t carry = 0;
    for (int i = 0; i < N; ++i) {
        const std::uint64_t t = a.w[i] + carry;
        const std::uint64_t c1 = t < carry ? 1u : 0u;
        r.w[i] = t + b.w[i];
        carry = c1 + (r.w[i] < t ? 1u : 0u);
    }
    return r;
}
template <int N>
wint<N> wint_sub(const wint<N>& a, const wint<N>& b) noexcept {
    return wint_add(a, wint_negate(b));
}
// Signed product of an int64 and a 2-limb value (|.| < 2^127), exact in N >= 3 limbs.
template <int N>
wint<N> wint_mul(std::int64_t a, const wint<2>& b) noexcept {
    static_assert(N >= 3, "wint_mul: at least three limbs");
    const bool na = a < 0, nb = wint_negative(b);
    const std::uint64_t ma = na ? 0u - static_cast<std::uint64_t>(a) : static_cast<std::uint64_t>(a);
    const wint<2> mb = nb ? wint_negate(b) : b;
    const fixed_u128 p0 = static_cast<fixed_u128>(ma) * mb.w[0];
    const fixed_u128 p1 = static_cast<fixed_u128>(ma) * mb.w[1] + static_cast<std::uint64_t>(p0 >> 64);
    wint<N> r;
    r.w[0] = static_cast<std::uint64_t>(p0);
    r.w[1] = static_cast<std::uint64_t>(p1);
    r.w[2] = static_cast<std::uint64_t>(p1 >> 64);
    for (int i = 3; i < N; ++i) r.w[i] = 0;
    return na != nb ? wint_negate(r) : r;
}
// Signed product of an A-limb and a B-limb value, computed on magnitudes, exact in N limbs when it fits.
template <int N, int A, int B>
wint<N> wint_mul(const wint<A>& a, const wint<B>& b) noexcept {
    const bool na = wint_negative(a), nb = wint_negative(b);
    const wint<A> ma = na ? wint_negate(a) : a;
    const wint<B> mb = nb ? wint_negate(b) : b;
    wint<N> r;
    for (int i = 0; i < N; ++i) r.w[i] = 0;
    for (int i = 0; i < A && i < N; ++i) {
        if (ma.w[i] == 0) continue;
        std::uint64_t carry = 0;
        int j = 0;
        for (; j < B && i + j < N; ++j) {
            const fixed_u128 t = static_cast<fixed_u128>(ma.w[i]) * mb.w[j] + r.w[i + j] + carry;
            r.w[i + j] = static_cast<std::uint64_t>(t);
            carry = static_cast<std::uint64_t>(t >> 64);
        }
        for (int k = i + j; k < N && carry != 0; ++k) {
            r.w[k] += carry;
            carry = r.w[k] < carry ? 1u : 0u;
        }
    }
    return na != nb ? wint_negate(r) : r;
}
template <int N>
int wint_sign(const wint<N>& a) noexcept {
    if (wint_negative(a)) return -1;
    for (int i = 0; i < N; ++i)
        if (a.w[i] != 0) return 1;
    return 0;
}
inline int sign128(fixed_i128 v) noexcept { return (v > 0) - (v < 0); }

// Loads n points (3 coordinates each) in a common fixed frame and returns the differences p_i - p_{n-1}
// (i < n - 1) and their largest magnitude; false when the coordinates do not share a frame.
inline bool fixed_differences(const double* const* p, int n, std::int64_t* x, std::int64_t* y, std::int64_t* z,
                              std::int64_t& big) noexcept {
    double v[15];
    for (int i = 0; i < n; ++i)
        for (int k = 0; k < 3; ++k) v[3 * i + k] = p[i][k];
    int e = 0;
    if (!fixed_frame(v, 3 * n, e)) return false;
    const std::int64_t ox = fixed_value(v[3 * (n - 1)], e), oy = fixed_value(v[3 * (n - 1) + 1], e),
                       oz = fixed_value(v[3 * (n - 1) + 2], e);
    std::uint64_t acc = 0;
    for (int i = 0; i < n - 1; ++i) {
        x[i] = fixed_value(v[3 * i], e) - ox;
        y[i] = fixed_value(v[3 * i + 1], e) - oy;
        z[i] = fixed_value(v[3 * i + 2], e) - oz;
        for (const std::int64_t t : {x[i], y[i], z[i]}) acc |= t < 0 ? 0u - static_cast<std::uint64_t>(t) : static_cast<std::uint64_t>(t);
    }
    big = static_cast<std::int64_t>(acc);  // >= the largest |difference|, < 2^62
    return true;
}

// Shewchuk-orientation determinant det[a - d, b - d, c - d], exactly; ok = false when no fixed frame fits.
inline int orient3d_fixed_shewchuk(const double* a, const double* b, const double* c, const double* d,
                                   bool& ok) noexcept {
    const double* p[4] = {a, b, c, d};
    std::int64_t x[3], y[3], z[3], big = 0;
    ok = fixed_differences(p, 4, x, y, z, big);
    if (!ok) return 0;
    if (big < (std::int64_t{1} << 20)) {  // 6 |d|^3 < 2^63: int64
        const std::int64_t det = z[0] * (x[1] * y[2] - x[2] * y[1]) + z[1] * (x[2] * y[0] - x[0] * y[2]) +
                                 z[2] * (x[0] * y[1] - x[1] * y[0]);
        return (det > 0) - (det < 0);
    }
    auto minor = [&](int i, int j) {  // |.| < 2^125
        return static_cast<fixed_i128>(x[i]) * y[j] - static_cast<fixed_i128>(x[j]) * y[i];
    };
    if (big < (std::int64_t{1} << 41)) {  // 6 |d|^3 < 2^127: int128
        const fixed_i128 det = z[0] * minor(1, 2) + z[1] * minor(2, 0) + z[2] * minor(0, 1);
        return sign128(det);
    }
    const wint<3> det = wint_add(wint_add(wint_mul<3>(z[0], wint_from<2>(minor(1, 2))),
                                          wint_mul<3>(z[1], wint_from<2>(minor(2, 0)))),
                                 wint_mul<3>(z[2], wint_from<2>(minor(0, 1))));  // |.| < 3 * 2^187
    return wint_sign(det);
}

// Below this bound on the differences the fixed-point insphere needs no more than 128-bit integers (cheap).
constexpr std::int64_t k_insphere_fixed_cheap = std::int64_t{1} << 24;
// Shewchuk-orientation insphere determinant of the fixed-point differences x, y, z (relative to e; |.| <= big).
inline int insphere_fixed_differences(const std::int64_t* x, const std::int64_t* y, const std::int64_t* z,
                                      std::int64_t big) noexcept {
    if (big < (std::int64_t{1} << 10)) {  // every intermediate below 72 |d|^5 < 2^57: int64
        const std::int64_t ab = x[0] * y[1] - x[1] * y[0], bc = x[1] * y[2] - x[2] * y[1];
        const std::int64_t cd = x[2] * y[3] - x[3] * y[2], da = x[3] * y[0] - x[0] * y[3];
        const std::int64_t ac = x[0] * y[2] - x[2] * y[0], bd = x[1] * y[3] - x[3] * y[1];
        const std::int64_t abc = z[0] * bc - z[1] * ac + z[2] * ab;
        const std::int64_t bcd = z[1] * cd - z[2] * bd + z[3] * bc;
        const std::int64_t cda = z[2] * da + z[3] * ac + z[0] * cd;
        const std::int64_t dab = z[3] * ab + z[0] * bd + z[1] * da;
        std::int64_t l[4];
        for (int i = 0; i < 4; ++i) l[i] = x[i] * x[i] + y[i] * y[i] + z[i] * z[i];
        const std::int64_t det = (l[3] * abc - l[2] * dab) + (l[1] * cda - l[0] * bcd);
        return (det > 0) - (det < 0);
    }
    auto minor = [&](int i, int j) {  // |.| < 2 |d|^2 < 2^125
        return static_cast<fixed_i128>(x[i]) * y[j] - static_cast<fixed_i128>(x[j]) * y[i];
    };
    const fixed_i128 ab = minor(0, 1), bc = minor(1, 2), cd = minor(2, 3), da = minor(3, 0), ac = minor(0, 2),
                     bd = minor(1, 3);
    fixed_i128 l[4];  // < 3 |d|^2 < 2^126
    for (int i = 0; i < 4; ++i)
        l[i] = static_cast<fixed_i128>(x[i]) * x[i] + static_cast<fixed_i128>(y[i]) * y[i] +
               static_cast<fixed_i128>(z[i]) * z[i];
    if (big < k_insphere_fixed_cheap) {  // 72 |d|^5 < 2^127: int128
        const fixed_i128 abc = z[0] * bc - z[1] * ac + z[2] * ab;
        const fixed_i128 bcd = z[1] * cd - z[2] * bd + z[3] * bc;
        const fixed_i128 cda = z[2] * da + z[3] * ac + z[0] * cd;
        const fixed_i128 dab = z[3] * ab + z[0] * bd + z[1] * da;
        return sign128((l[3] * abc - l[2] * dab) + (l[1] * cda - l[0] * bcd));
    }
    const wint<2> wab = wint_from<2>(ab), wbc = wint_from<2>(bc), wcd = wint_from<2>(cd), wda = wint_from<2>(da),
                  wac = wint_from<2>(ac), wbd = wint_from<2>(bd), nac = wint_from<2>(-ac), nbd = wint_from<2>(-bd);
    auto tri = [&](int i, const wint<2>& m1, int j, const wint<2>& m2, int k, const wint<2>& m3) {  // < 6 |d|^3
        return wint_add(wint_add(wint_mul<3>(z[i], m1), wint_mul<3>(z[j], m2)), wint_mul<3>(z[k], m3));
    };
    const wint<3> abc = tri(0, wbc, 1, nac, 2, wab);
    const wint<3> bcd = tri(1, wcd, 2, nbd, 3, wbc);
    const wint<3> cda = tri(2, wda, 3, wac, 0, wcd);
    const wint<3> dab = tri(3, wab, 0, wbd, 1, wda);
    wint<2> wl[4];
    for (int i = 0; i < 4; ++i) wl[i] = wint_from<2>(l[i]);
    const wint<5> det = wint_add(wint_sub(wint_mul<5>(wl[3], abc), wint_mul<5>(wl[2], dab)),
                                 wint_sub(wint_mul<5>(wl[1], cda), wint_mul<5>(wl[0], bcd)));  // < 72 |d|^5 < 2^317
    return wint_sign(det);
}
// Shewchuk-orientation insphere determinant (relative to e), exactly; ok as above.
inline int insphere_fixed_shewchuk(const double* a, const double* b, const double* c, const double* d,
                                   const double* e, bool& ok) noexcept {
    const double* p[5] = {a, b, c, d, e};
    std::int64_t x[4], y[4], z[4], big = 0;
    ok = fixed_differences(p, 5, x, y, z, big);
    if (!ok) return 0;
    return insphere_fixed_differences(x, y, z, big);
}
#endif  // __SIZEOF_INT128__

constexpr double k_eps = std::numeric_limits<double>::epsilon() * 0.5;  // 2^-53, Shewchuk's epsilon
constexpr double k_ccw_bound_a = (3.0 + 16.0 * k_eps) * k_eps;
constexpr double k_o3d_bound_a = (7.0 + 56.0 * k_eps) * k_eps;
constexpr double k_icc_bound_a = (10.0 + 96.0 * k_eps) * k_eps;
constexpr double k_isp_bound_a = (16.0 + 224.0 * k_eps) * k_eps;

inline int sgn(double v) noexcept { return (v > 0.0) - (v < 0.0); }

// Shewchuk's orient2d: det[a - c, b - c] (= loco's orient2d).
inline int orient2d_exact(const double* a, const double* b, const double* c) noexcept {
    const auto acx = diff_xp(a[0], c[0]), acy = diff_xp(a[1], c[1]);
    const auto bcx = diff_xp(b[0], c[0]), bcy = diff_xp(b[1], c[1]);
    return sign(acx * bcy - acy * bcx);
}
// Filtered value: returns true and the approximate determinant when its sign is certain.
inline bool orient2d_filter(const double* a, const double* b, const double* c, double& det,
                            double* bound_out = nullptr) noexcept {
    const double detleft = (a[0] - c[0]) * (b[1] - c[1]);
    const double detright = (a[1] - c[1]) * (b[0] - c[0]);
    det = detleft - detright;
    const double bound = k_ccw_bound_a * (std::fabs(detleft) + std::fabs(detright));
    if (bound_out) *bound_out = bound;
    return det > bound || -det > bound;
}
// The exact determinant rounded to a double (relative error of a few ulps), for accurate barycentric weights.
inline double orient2d_exact_value(const double* a, const double* b, const double* c) noexcept {
    const auto acx = diff_xp(a[0], c[0]), acy = diff_xp(a[1], c[1]);
    const auto bcx = diff_xp(b[0], c[0]), bcy = diff_xp(b[1], c[1]);
    const auto e = acx * bcy - acy * bcx;
    double v = 0;
    for (int i = 0; i < e.n; ++i) v += e.c[i];
    return v;
}

// Shewchuk's orient3d: det[a - d, b - d, c - d] = -(loco's orient3d(a, b, c, d)).
inline bool orient3d_filter_shewchuk(const double* a, const double* b, const double* c, const double* d,
                                     double& det, double* bound_out = nullptr) noexcept {
    const double adx = a[0] - d[0], bdx = b[0] - d[0], cdx = c[0] - d[0];
    const double ady = a[1] - d[1], bdy = b[1] - d[1], cdy = c[1] - d[1];
    const double adz = a[2] - d[2], bdz = b[2] - d[2], cdz = c[2] - d[2];
    const double bdxcdy = bdx * cdy, cdxbdy = cdx * bdy;
    const double cdxady = cdx * ady, adxcdy = adx * cdy;
    const double adxbdy = adx * bdy, bdxady = bdx * ady;
    det = adz * (bdxcdy - cdxbdy) + bdz * (cdxady - adxcdy) + cdz * (adxbdy - bdxady);
    const double permanent = (std::fabs(bdxcdy) + std::fabs(cdxbdy)) * std::fabs(adz) +
                             (std::fabs(cdxady) + std::fabs(adxcdy)) * std::fabs(bdz) +
                             (std::fabs(adxbdy) + std::fabs(bdxady)) * std::fabs(cdz);
    const double bound = k_o3d_bound_a * permanent;
    if (bound_out) *bound_out = bound;
    return det > bound || -det > bound;
}
// The exact expansion of Shewchuk's orient3d determinant (shared by the sign and the rounded value below).
inline auto orient3d_exact_expansion_shewchuk(const double* a, const double* b, const double* c,
                                              const double* d) noexcept {
    const auto adx = diff_xp(a[0], d[0]), bdx = diff_xp(b[0], d[0]), cdx = diff_xp(c[0], d[0]);
    const auto ady = diff_xp(a[1], d[1]), bdy = diff_xp(b[1], d[1]), cdy = diff_xp(c[1], d[1]);
    const auto adz = diff_xp(a[2], d[2]), bdz = diff_xp(b[2], d[2]), cdz = diff_xp(c[2], d[2]);
    return adz * (bdx * cdy - cdx * bdy) + bdz * (cdx * ady - adx * cdy) + cdz * (adx * bdy - bdx * ady);
}
inline double orient3d_exact_value_shewchuk(const double* a, const double* b, const double* c,
                                            const double* d) noexcept {
    const auto e = orient3d_exact_expansion_shewchuk(a, b, c, d);
    double v = 0;
    for (int i = 0; i < e.n; ++i) v += e.c[i];  // increasing magnitude, non-overlapping: faithful enough
    return v;
}
inline int orient3d_exact_shewchuk(const double* a, const double* b, const double* c, const double* d) noexcept {
    return sign(orient3d_exact_expansion_shewchuk(a, b, c, d));
}
// Exact shortcut for the commonest undecided case, points on an axis-aligned plane (a library's v_l = 0 or
// omega = 0 samples): when one coordinate of a, b, c equals d's exactly (a[k] - d[k] == 0 in IEEE arithmetic iff
// a[k] == d[k]), a column of the determinant is exactly zero and so is the determinant.
inline bool orient3d_zero_column(const double* a, const double* b, const double* c, const double* d) noexcept {
    for (int k = 0; k < 3; ++k)
        if (a[k] == d[k] && b[k] == d[k] && c[k] == d[k]) return true;
    return false;
}

// Shewchuk's incircle (relative to d): > 0 iff d inside circle abc for counter-clockwise a, b, c.
inline bool incircle_filter(const double* a, const double* b, const double* c, const double* d,
                            double& det) noexcept {
    const double adx = a[0] - d[0], bdx = b[0] - d[0], cdx = c[0] - d[0];
    const double ady = a[1] - d[1], bdy = b[1] - d[1], cdy = c[1] - d[1];
    const double bdxcdy = bdx * cdy, cdxbdy = cdx * bdy, alift = adx * adx + ady * ady;
    const double cdxady = cdx * ady, adxcdy = adx * cdy, blift = bdx * bdx + bdy * bdy;
    const double adxbdy = adx * bdy, bdxady = bdx * ady, clift = cdx * cdx + cdy * cdy;
    det = alift * (bdxcdy - cdxbdy) + blift * (cdxady - adxcdy) + clift * (adxbdy - bdxady);
    const double permanent = (std::fabs(bdxcdy) + std::fabs(cdxbdy)) * alift +
                             (std::fabs(cdxady) + std::fabs(adxcdy)) * blift +
                             (std::fabs(adxbdy) + std::fabs(bdxady)) * clift;
    const double bound = k_icc_bound_a * permanent;
    return det > bound || -det > bound;
}
template <class E>
int incircle_from(const E& adx, const E& ady, const E& bdx, const E& bdy, const E& cdx, const E& cdy) noexcept {
    const auto alift = adx * adx + ady * ady;
    const auto blift = bdx * bdx + bdy * bdy;
    const auto clift = cdx * cdx + cdy * cdy;
    return sign(alift * (bdx * cdy - cdx * bdy) + blift * (cdx * ady - adx * cdy) + clift * (adx * bdy - bdx * ady));
}
inline int incircle_exact(const double* a, const double* b, const double* c, const double* d) noexcept {
    const auto adx = diff_xp(a[0], d[0]), bdx = diff_xp(b[0], d[0]), cdx = diff_xp(c[0], d[0]);
    const auto ady = diff_xp(a[1], d[1]), bdy = diff_xp(b[1], d[1]), cdy = diff_xp(c[1], d[1]);
    if (adx.n == 1 && bdx.n == 1 && cdx.n == 1 && ady.n == 1 && bdy.n == 1 && cdy.n == 1)  // exact differences
        return incircle_from(make_xp(adx.c[0]), make_xp(ady.c[0]), make_xp(bdx.c[0]), make_xp(bdy.c[0]),
                             make_xp(cdx.c[0]), make_xp(cdy.c[0]));
    return incircle_from(adx, ady, bdx, bdy, cdx, cdy);
}

// Shewchuk's insphere determinant (relative to e) and its permanent, evaluated in the arithmetic type T (double for
// insphere_filter, long double for insphere_filter_long): the differences are formed in T from the double inputs,
// then every product and sum is one rounded T operation, in the order Shewchuk's error bound A assumes.
template <class T>
inline void insphere_det_permanent(const double* a, const double* b, const double* c, const double* d, const double* e,
                                   T& det, T& permanent) noexcept {
    const T ex = static_cast<T>(e[0]), ey = static_cast<T>(e[1]), ez = static_cast<T>(e[2]);
    const T aex = static_cast<T>(a[0]) - ex, bex = static_cast<T>(b[0]) - ex;
    const T cex = static_cast<T>(c[0]) - ex, dex = static_cast<T>(d[0]) - ex;
    const T aey = static_cast<T>(a[1]) - ey, bey = static_cast<T>(b[1]) - ey;
    const T cey = static_cast<T>(c[1]) - ey, dey = static_cast<T>(d[1]) - ey;
    const T aez = static_cast<T>(a[2]) - ez, bez = static_cast<T>(b[2]) - ez;
    const T cez = static_cast<T>(c[2]) - ez, dez = static_cast<T>(d[2]) - ez;
    const T aexbey = aex * bey, bexaey = bex * aey, ab = aexbey - bexaey;
    const T bexcey = bex * cey, cexbey = cex * bey, bc = bexcey - cexbey;
    const T cexdey = cex * dey, dexcey = dex * cey, cd = cexdey - dexcey;
    const T dexaey = dex * aey, aexdey = aex * dey, da = dexaey - aexdey;
    const T aexcey = aex * cey, cexaey = cex * aey, ac = aexcey - cexaey;
    const T bexdey = bex * dey, dexbey = dex * bey, bd = bexdey - dexbey;
    const T abc = aez * bc - bez * ac + cez * ab;
    const T bcd = bez * cd - cez * bd + dez * bc;
    const T cda = cez * da + dez * ac + aez * cd;
    const T dab = dez * ab + aez * bd + bez * da;
    const T alift = aex * aex + aey * aey + aez * aez;
    const T blift = bex * bex + bey * bey + bez * bez;
    const T clift = cex * cex + cey * cey + cez * cez;
    const T dlift = dex * dex + dey * dey + dez * dez;
    det = (dlift * abc - clift * dab) + (blift * cda - alift * bcd);
    const T az = std::fabs(aez), bz = std::fabs(bez), cz = std::fabs(cez), dz = std::fabs(dez);
    const T p_ab = std::fabs(aexbey) + std::fabs(bexaey), p_bc = std::fabs(bexcey) + std::fabs(cexbey);
    const T p_cd = std::fabs(cexdey) + std::fabs(dexcey), p_da = std::fabs(dexaey) + std::fabs(aexdey);
    const T p_ac = std::fabs(aexcey) + std::fabs(cexaey), p_bd = std::fabs(bexdey) + std::fabs(dexbey);
    permanent = (p_cd * bz + p_bd * cz + p_bc * dz) * alift + (p_da * cz + p_ac * dz + p_cd * az) * blift +
                (p_ab * dz + p_bd * az + p_da * bz) * clift + (p_bc * az + p_ac * bz + p_ab * cz) * dlift;
}
// Shewchuk's insphere (relative to e). For loco-positive a, b, c, d (Shewchuk-negative) it is < 0 iff e inside.
inline bool insphere_filter(const double* a, const double* b, const double* c, const double* d, const double* e,
                            double& det, double* permanent_out = nullptr) noexcept {
    double permanent;
    insphere_det_permanent(a, b, c, d, e, det, permanent);
    const double bound = k_isp_bound_a * permanent;
    if (permanent_out) *permanent_out = permanent;
    return det > bound || -det > bound;
}
// Semi-static variant of insphere_filter: the same determinant, with a cheaper, looser bound. Every term of
// Shewchuk's permanent is at most 6 MX MY MZ lift_i (MX = max_i |x_i - e_x| etc., over the computed differences),
// so the permanent is at most 24 MX MY MZ max_i lift_i; both sides are sums and products of non-negative rounded
// values (at most 14 roundings in all, each monotone), so K = 24 A (1 + 1e-12) times the rounded product bounds
// Shewchuk's A * permanent. A false return only means "not decided here": callers fall back to insphere_filter and
// the exact stages.
inline bool insphere_filter_semi(const double* a, const double* b, const double* c, const double* d, const double* e,
                                 double& det) noexcept {
    const double aex = a[0] - e[0], bex = b[0] - e[0], cex = c[0] - e[0], dex = d[0] - e[0];
    const double aey = a[1] - e[1], bey = b[1] - e[1], cey = c[1] - e[1], dey = d[1] - e[1];
    const double aez = a[2] - e[2], bez = b[2] - e[2], cez = c[2] - e[2], dez = d[2] - e[2];
    const double ab = aex * bey - bex * aey;
    const double bc = bex * cey - cex * bey;
    const double cd = cex * dey - dex * cey;
    const double da = dex * aey - aex * dey;
    const double ac = aex * cey - cex * aey;
    const double bd = bex * dey - dex * bey;
    const double abc = aez * bc - bez * ac + cez * ab;
    const double bcd = bez * cd - cez * bd + dez * bc;
    const double cda = cez * da + dez * ac + aez * cd;
    const double dab = dez * ab + aez * bd + bez * da;
    const double alift = aex * aex + aey * aey + aez * aez;
    const double blift = bex * bex + bey * bey + bez * bez;
    const double clift = cex * cex + cey * cey + cez * cez;
    const double dlift = dex * dex + dey * dey + dez * dez;
    det = (dlift * abc - clift * dab) + (blift * cda - alift * bcd);
    const double mx = max_abs4(aex, bex, cex, dex), my = max_abs4(aey, bey, cey, dey);
    const double mz = max_abs4(aez, bez, cez, dez), ml = max_abs4(alift, blift, clift, dlift);
    constexpr double k = 24.0 * k_isp_bound_a * (1.0 + 1e-12);
    const double bound = k * (((mx * my) * mz) * ml);
    return det > bound || -det > bound;
}
// The same filter evaluated in long double (x87 extended precision on x86-64: a 64-bit significand, so differences
// of doubles within 11 binary orders of magnitude are exact and the bound is 2^11 times tighter). Shewchuk's bound A
// = (16 + 224 u) u holds for any binary floating-point format with round-to-nearest and unit roundoff u (here
// epsilon / 2 of long double; where long double is double this is the double filter again, still correct). It
// settles most nearly-but-not-exactly cospherical inputs (e.g. library samples whose coordinates were rounded) for a
// fraction of the exact stages' cost; exactly cospherical ones still need them.
inline bool insphere_filter_long(const double* a, const double* b, const double* c, const double* d, const double* e,
                                 int& sign) noexcept {
    using L = long double;
    L det, permanent;
    insphere_det_permanent(a, b, c, d, e, det, permanent);
    constexpr L u = std::numeric_limits<L>::epsilon() / 2;
    constexpr L bound_a = (16 + 224 * u) * u;
    const L bound = bound_a * permanent;
    if (det > bound) sign = 1;
    else if (-det > bound) sign = -1;
    else return false;
    return true;
}
// The insphere determinant (relative to e) of the differences x, y, z, in the arithmetic of E (exact for expansions).
template <class E>
auto insphere_det(const E (&x)[4], const E (&y)[4], const E (&z)[4]) {
    const auto ab = x[0] * y[1] - x[1] * y[0];
    const auto bc = x[1] * y[2] - x[2] * y[1];
    const auto cd = x[2] * y[3] - x[3] * y[2];
    const auto da = x[3] * y[0] - x[0] * y[3];
    const auto ac = x[0] * y[2] - x[2] * y[0];
    const auto bd = x[1] * y[3] - x[3] * y[1];
    const auto abc = z[0] * bc - z[1] * ac + z[2] * ab;
    const auto bcd = z[1] * cd - z[2] * bd + z[3] * bc;
    const auto cda = z[2] * da + z[3] * ac + z[0] * cd;
    const auto dab = z[3] * ab + z[0] * bd + z[1] * da;
    const auto alift = x[0] * x[0] + y[0] * y[0] + z[0] * z[0];
    const auto blift = x[1] * x[1] + y[1] * y[1] + z[1] * z[1];
    const auto clift = x[2] * x[2] + y[2] * y[2] + z[2] * z[2];
    const auto dlift = x[3] * x[3] + y[3] * y[3] + z[3] * z[3];
    return (dlift * abc - clift * dab) + (blift * cda - alift * bcd);
}
template <class E>
int insphere_from(const E (&x)[4], const E (&y)[4], const E (&z)[4]) {
    return sign(insphere_det(x, y, z));
}
constexpr double k_isp_bound_b = (5.0 + 72.0 * k_eps) * k_eps;
inline int insphere_exact_shewchuk(const double* a, const double* b, const double* c, const double* d,
                                   const double* e, double permanent) {
    const double* p[4] = {a, b, c, d};
    xp<2> dx[3][4];
    bool exact_differences = true;
    for (int k = 0; k < 3; ++k)
        for (int i = 0; i < 4; ++i) {
            dx[k][i] = diff_xp(p[i][k], e[k]);
            exact_differences = exact_differences && dx[k][i].n == 1;
        }
    {
        // Stage 2 when every difference is a double (the expansions are then exact), else Shewchuk's stage B: the
        // determinant of the rounded differences, decisive when it clears its proven error bound. Stack expansions.
        xp<1> x[4], y[4], z[4];
        for (int i = 0; i < 4; ++i) {
            x[i] = make_xp(dx[0][i].c[dx[0][i].n - 1]);
            y[i] = make_xp(dx[1][i].c[dx[1][i].n - 1]);
            z[i] = make_xp(dx[2][i].c[dx[2][i].n - 1]);
        }
        const auto det = insphere_det(x, y, z);
        if (exact_differences) return sign(det);
        double v = 0;
        for (int i = 0; i < det.n; ++i) v += det.c[i];
        const double bound = k_isp_bound_b * permanent;
        if (v > bound || -v > bound) return sgn(v);
    }
    dxp x[4], y[4], z[4];  // stage 3: general, growable
    for (int i = 0; i < 4; ++i) {
        x[i] = to_dxp(dx[0][i]);
        y[i] = to_dxp(dx[1][i]);
        z[i] = to_dxp(dx[2][i]);
    }
    return insphere_from(x, y, z);
}

}  // namespace detail

// ---- public predicates (double) ---------------------------------------------------------------------------------
inline int orient2d(const double* a, const double* b, const double* c) noexcept {
    double det;
    if (detail::orient2d_filter(a, b, c, det)) return detail::sgn(det);
    return detail::orient2d_exact(a, b, c);
}
inline int orient3d(const double* a, const double* b, const double* c, const double* d) noexcept {
    double det;
    if (detail::orient3d_filter_shewchuk(b, a, c, d, det)) return detail::sgn(det);  // swap a, b: loco's sign
    if (detail::orient3d_zero_column(a, b, c, d)) return 0;
#if defined(LOCO_GEOMETRY_FIXED_STAGE)
    bool fixed_ok;
    const int fs = detail::orient3d_fixed_shewchuk(b, a, c, d, fixed_ok);
    if (fixed_ok) return fs;
#endif
    return detail::orient3d_exact_shewchuk(b, a, c, d);
}
inline int incircle(const double* a, const double* b, const double* c, const double* d) noexcept {
    double det;
    if (detail::incircle_filter(a, b, c, d, det)) return detail::sgn(det);
    return detail::incircle_exact(a, b, c, d);
}
inline int insphere(const double* a, const double* b, const double* c, const double* d, const double* e) {
    double det, permanent;
    if (detail::insphere_filter(a, b, c, d, e, det, &permanent)) return -detail::sgn(det);
    // Exact in 64/128-bit integers when the coordinates share a narrow fixed-point frame (integer grids: cheapest),
    // else the long double filter, then the wide fixed-point or expansion stages. A double determinant that is not
    // exactly 0 (nearly but not exactly cospherical, e.g. library samples with rounded coordinates such as v / 3)
    // tries the long double filter before the fixed-point framing, which it then mostly does not need; an exact 0
    // (small integer coordinates, exactly cospherical: the grid) keeps the cheap integer stage first. Only the cost
    // depends on this order: every stage is exact or certified.
    int ls = 0;
    const bool long_first = det != 0;
    if (long_first && detail::insphere_filter_long(a, b, c, d, e, ls)) return -ls;
#if defined(LOCO_GEOMETRY_FIXED_STAGE)
    const double* p[5] = {a, b, c, d, e};
    std::int64_t x[4], y[4], z[4], big = 0;
    const bool framed = detail::fixed_differences(p, 5, x, y, z, big);
    if (framed && big < detail::k_insphere_fixed_cheap) return -detail::insphere_fixed_differences(x, y, z, big);
#endif
    if (!long_first && detail::insphere_filter_long(a, b, c, d, e, ls)) return -ls;
#if defined(LOCO_GEOMETRY_FIXED_STAGE)
    if (framed) return -detail::insphere_fixed_differences(x, y, z, big);
#endif
    return -detail::insphere_exact_shewchuk(a, b, c, d, e, permanent);
}
// Orientation of two points on a line: sign(b - a) (exact in IEEE arithmetic).
inline int orient1d(const double* a, const double* b) noexcept { return detail::sgn(b[0] - a[0]); }

// std::array overloads, double and float (promoted).
template <class Scalar, std::size_t N>
std::array<double, N> promote(const std::array<Scalar, N>& p) noexcept {
    std::array<double, N> r{};
    for (std::size_t i = 0; i < N; ++i) r[i] = static_cast<double>(p[i]);
    return r;
}
template <class Scalar>
int orient2d(const std::array<Scalar, 2>& a, const std::array<Scalar, 2>& b, const std::array<Scalar, 2>& c) noexcept {
    const auto pa = promote(a), pb = promote(b), pc = promote(c);
    return orient2d(pa.data(), pb.data(), pc.data());
}
template <class Scalar>
int orient3d(const std::array<Scalar, 3>& a, const std::array<Scalar, 3>& b, const std::array<Scalar, 3>& c,
             const std::array<Scalar, 3>& d) noexcept {
    const auto pa = promote(a), pb = promote(b), pc = promote(c), pd = promote(d);
    return orient3d(pa.data(), pb.data(), pc.data(), pd.data());
}
template <class Scalar>
int incircle(const std::array<Scalar, 2>& a, const std::array<Scalar, 2>& b, const std::array<Scalar, 2>& c,
             const std::array<Scalar, 2>& d) noexcept {
    const auto pa = promote(a), pb = promote(b), pc = promote(c), pd = promote(d);
    return incircle(pa.data(), pb.data(), pc.data(), pd.data());
}
template <class Scalar>
int insphere(const std::array<Scalar, 3>& a, const std::array<Scalar, 3>& b, const std::array<Scalar, 3>& c,
             const std::array<Scalar, 3>& d, const std::array<Scalar, 3>& e) {
    const auto pa = promote(a), pb = promote(b), pc = promote(c), pd = promote(d), pe = promote(e);
    return insphere(pa.data(), pb.data(), pc.data(), pd.data(), pe.data());
}

// ---- symbolically perturbed in-sphere tests, in dimension D = 1, 2, 3 ---------------------------------------------
// p[0..D] is a positively oriented simplex (orientD > 0), p[D+1] the query; ids[] are distinct integers naming the
// points (a larger id gets a larger perturbation of its lifted coordinate). Returns true iff the query is strictly
// inside the perturbed circumsphere ("in conflict"). For distinct points this is never undecided.
template <int D>
int orient_d(const double* const* q) noexcept {
    if constexpr (D == 1) return orient1d(q[0], q[1]);
    else if constexpr (D == 2) return orient2d(q[0], q[1], q[2]);
    else return orient3d(q[0], q[1], q[2], q[3]);
}
template <int D>
bool in_sphere_sos(const double* const* p, const int* ids) {
    static_assert(D >= 1 && D <= 3, "in_sphere_sos: D is 1, 2 or 3");
    // R = det of rows (p_k - p_0, |p_k - p_0|^2), k = 1..D+1; the query is inside iff R < 0.
    int r;
    if constexpr (D == 1) {
        r = detail::sgn(p[1][0] - p[0][0]) * detail::sgn(p[2][0] - p[0][0]) * detail::sgn(p[2][0] - p[1][0]);
    } else if constexpr (D == 2) {
        r = -incircle(p[0], p[1], p[2], p[3]);
    } else {
        r = -insphere(p[0], p[1], p[2], p[3], p[4]);
    }
    if (r != 0) return r < 0;
    // Perturbed: R + sum_k eps_k * s_k with s_k = (-1)^(D+1) (-1)^k orient(points other than k, in order).
    int order[D + 2];
    for (int k = 0; k < D + 2; ++k) order[k] = k;
    for (int i = 1; i < D + 2; ++i)  // sort positions by decreasing id (largest perturbation first)
        for (int j = i; j > 0 && ids[order[j]] > ids[order[j - 1]]; --j) {
            const int t = order[j];
            order[j] = order[j - 1];
            order[j - 1] = t;
        }
    for (int oi = 0; oi < D + 2; ++oi) {
        const int k = order[oi];
        const double* others[D + 1];
        for (int m = 0, w = 0; m < D + 2; ++m)
            if (m != k) others[w++] = p[m];
        const int o = orient_d<D>(others);
        if (o != 0) {
            const int s = (((D + 1 + k) & 1) ? -1 : 1) * o;
            return s < 0;
        }
    }
    return false;  // all points in a common hyperplane: cannot happen for a valid simplex
}

}  // namespace loco::geometry

#endif
