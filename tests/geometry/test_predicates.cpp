// Exact predicates against exact integer arithmetic (128-bit) on near-degenerate inputs where plain double
// evaluation gets the sign wrong, plus the symbolic perturbation's basic guarantees.
#include <loco/core/rng.hpp>
#include <loco/geometry/predicates.hpp>
#include <support/test_support.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace {

__extension__ typedef __int128 i128;

int sgn128(i128 v) { return (v > 0) - (v < 0); }

// Coordinates are integers (as doubles, |x| < 2^31); determinants computed exactly in 128 bits.
i128 I(double x) { return static_cast<i128>(static_cast<std::int64_t>(x)); }

int orient2d_int(const double* a, const double* b, const double* c) {
    return sgn128((I(b[0]) - I(a[0])) * (I(c[1]) - I(a[1])) - (I(b[1]) - I(a[1])) * (I(c[0]) - I(a[0])));
}
int orient3d_int(const double* a, const double* b, const double* c, const double* d) {
    const i128 ux = I(b[0]) - I(a[0]), uy = I(b[1]) - I(a[1]), uz = I(b[2]) - I(a[2]);
    const i128 vx = I(c[0]) - I(a[0]), vy = I(c[1]) - I(a[1]), vz = I(c[2]) - I(a[2]);
    const i128 wx = I(d[0]) - I(a[0]), wy = I(d[1]) - I(a[1]), wz = I(d[2]) - I(a[2]);
    return sgn128(ux * (vy * wz - vz * wy) - uy * (vx * wz - vz * wx) + uz * (vx * wy - vy * wx));
}
// > 0 iff d inside circle (a, b, c) counter-clockwise; small coordinates (|x| < 2^26).
int incircle_int(const double* a, const double* b, const double* c, const double* d) {
    const double* p[3] = {a, b, c};
    i128 m[3][3];
    for (int i = 0; i < 3; ++i) {
        const i128 x = I(p[i][0]) - I(d[0]), y = I(p[i][1]) - I(d[1]);
        m[i][0] = x;
        m[i][1] = y;
        m[i][2] = x * x + y * y;
    }
    return sgn128(m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                  m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]));
}
// > 0 iff e inside sphere (a, b, c, d) with orient3d(a, b, c, d) > 0; coordinates |x| < 2^20.
int insphere_int(const double* a, const double* b, const double* c, const double* d, const double* e) {
    const double* p[4] = {a, b, c, d};
    i128 m[4][4];
    for (int i = 0; i < 4; ++i) {
        const i128 x = I(p[i][0]) - I(e[0]), y = I(p[i][1]) - I(e[1]), z = I(p[i][2]) - I(e[2]);
        m[i][0] = x, m[i][1] = y, m[i][2] = z, m[i][3] = x * x + y * y + z * z;
    }
    auto det3 = [&](int r0, int r1, int r2, int c0, int c1, int c2) {
        return m[r0][c0] * (m[r1][c1] * m[r2][c2] - m[r1][c2] * m[r2][c1]) -
               m[r0][c1] * (m[r1][c0] * m[r2][c2] - m[r1][c2] * m[r2][c0]) +
               m[r0][c2] * (m[r1][c0] * m[r2][c1] - m[r1][c1] * m[r2][c0]);
    };
    // Expansion along column 3 (lifts).
    const i128 det = -m[0][3] * det3(1, 2, 3, 0, 1, 2) + m[1][3] * det3(0, 2, 3, 0, 1, 2) -
                     m[2][3] * det3(0, 1, 3, 0, 1, 2) + m[3][3] * det3(0, 1, 2, 0, 1, 2);
    // det = -(Shewchuk-style lifted determinant relative to e) with loco's orientation: sign chosen so that inside > 0
    // for a loco-positive tetrahedron (checked below on a unit example).
    return -sgn128(det);
}

double naive_orient2d(const double* a, const double* b, const double* c) {
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}
double naive_orient3d(const double* a, const double* b, const double* c, const double* d) {
    const double ux = b[0] - a[0], uy = b[1] - a[1], uz = b[2] - a[2];
    const double vx = c[0] - a[0], vy = c[1] - a[1], vz = c[2] - a[2];
    const double wx = d[0] - a[0], wy = d[1] - a[1], wz = d[2] - a[2];
    return ux * (vy * wz - vz * wy) - uy * (vx * wz - vz * wx) + uz * (vx * wy - vy * wx);
}
int s(double v) { return (v > 0) - (v < 0); }

// Every integer point (x, y, z) with x^2 + y^2 + z^2 = r^2 (exactly cospherical inputs).
std::vector<std::array<double, 3>> integer_sphere_points(int r) {
    std::vector<std::array<double, 3>> pts;
    for (int x = -r; x <= r; ++x)
        for (int y = -r; y <= r; ++y) {
            const int z2 = r * r - x * x - y * y;
            if (z2 < 0) continue;
            const int z = static_cast<int>(std::lround(std::sqrt(static_cast<double>(z2))));
            if (z * z != z2) continue;
            pts.push_back({{double(x), double(y), double(z)}});
            if (z) pts.push_back({{double(x), double(y), double(-z)}});
        }
    return pts;
}

}  // namespace

using namespace loco::geometry;

TEST_CASE("predicates: sign conventions on simple cases") {
    const double a[3] = {0, 0, 0}, b[3] = {1, 0, 0}, c[3] = {0, 1, 0}, d[3] = {0, 0, 1};
    CHECK(orient2d(a, b, c) == 1);
    CHECK(orient2d(a, c, b) == -1);
    CHECK(orient3d(a, b, c, d) == 1);  // right-handed
    CHECK(orient3d(b, a, c, d) == -1);
    const double in[3] = {0.2, 0.2, 0.2}, out[3] = {2, 2, 2}, on[3] = {1, 1, 0};
    CHECK(insphere(a, b, c, d, in) == 1);
    CHECK(insphere(a, b, c, d, out) == -1);
    CHECK(insphere(a, b, c, d, on) == 0);  // (1,1,0) is on the sphere through the unit tetrahedron
    const double in2[2] = {0.3, 0.3}, on2[2] = {1, 1}, out2[2] = {2, 0.5};
    CHECK(incircle(a, b, c, in2) == 1);
    CHECK(incircle(a, b, c, on2) == 0);
    CHECK(incircle(a, b, c, out2) == -1);
    // the integer references agree with those conventions
    const double A[3] = {0, 0, 0}, B[3] = {10, 0, 0}, C[3] = {0, 10, 0}, D[3] = {0, 0, 10}, E[3] = {2, 2, 2};
    CHECK(insphere_int(A, B, C, D, E) == 1);
    CHECK(incircle_int(A, B, C, E) == 1);
    CHECK(orient3d_int(A, B, C, D) == 1);
}

TEST_CASE("predicates: orient2d near-degenerate (Kettner et al. grid) vs exact integers") {
    // Points (2^52 + i, 2^52 + j) * 2^-53 + base near the line through (12, 12)-(24, 24), scaled to integers.
    // Integer form: x = 2^52 + i ulps, far points 12 * 2^53 and 24 * 2^53 (exact doubles, < 2^58).
    const double base = 4503599627370496.0;  // 2^52
    const double q[2] = {12.0 * 9007199254740992.0, 12.0 * 9007199254740992.0};
    const double r[2] = {24.0 * 9007199254740992.0, 24.0 * 9007199254740992.0};
    int naive_wrong = 0, checked = 0;
    for (int i = 0; i < 64; ++i)
        for (int j = 0; j < 64; ++j) {
            // coordinates are multiples of 2^k near 2^52 * ... use the doubles representable near base*1: step 1
            const double p[2] = {base + i, base + j};
            const int exact = orient2d_int(p, q, r);
            CHECK(orient2d(p, q, r) == exact);
            naive_wrong += s(naive_orient2d(p, q, r)) != exact ? 1 : 0;
            ++checked;
        }
    MESSAGE("orient2d: plain double wrong on " << naive_wrong << " of " << checked);
    CHECK(naive_wrong > 0);  // the test set really is hard
}

TEST_CASE("predicates: orient3d near-coplanar vs exact integers") {
    loco::splitmix64 rng(loco_test::logged_seed(0x0123, "orient3d near-coplanar"));
    int naive_wrong = 0;
    for (int t = 0; t < 4000; ++t) {
        double a[3], b[3], c[3], d[3];
        for (int k = 0; k < 3; ++k) {
            a[k] = static_cast<double>(static_cast<std::int64_t>(rng.below(1u << 30)));
            b[k] = static_cast<double>(static_cast<std::int64_t>(rng.below(1u << 30)));
            c[k] = static_cast<double>(static_cast<std::int64_t>(rng.below(1u << 30)));
        }
        // d = a + m (b - a) + k (c - a) (exactly coplanar) plus a jitter in {-1, 0, 1}
        const std::int64_t m = static_cast<std::int64_t>(rng.below(5)) - 2, kk = static_cast<std::int64_t>(rng.below(5)) - 2;
        for (int k = 0; k < 3; ++k) {
            const std::int64_t v = static_cast<std::int64_t>(a[k]) + m * (static_cast<std::int64_t>(b[k]) - static_cast<std::int64_t>(a[k])) +
                                   kk * (static_cast<std::int64_t>(c[k]) - static_cast<std::int64_t>(a[k])) +
                                   (static_cast<std::int64_t>(rng.below(3)) - 1);
            d[k] = static_cast<double>(v);
        }
        const int exact = orient3d_int(a, b, c, d);
        REQUIRE(orient3d(a, b, c, d) == exact);
        naive_wrong += s(naive_orient3d(a, b, c, d)) != exact ? 1 : 0;
    }
    MESSAGE("orient3d: plain double wrong on " << naive_wrong << " of 4000");
    CHECK(naive_wrong > 0);
}

TEST_CASE("predicates: incircle and insphere on cocircular / cospherical integer points vs exact integers") {
    loco::splitmix64 rng(loco_test::logged_seed(0x4567, "incircle/insphere cospherical"));
    // All integer points on the sphere of radius 85 (many of them), shifted and jittered below.
    const std::vector<std::array<double, 3>> sphere = integer_sphere_points(85);
    REQUIRE(sphere.size() > 50);
    const double scale = 3001.0;  // not a power of two: the plain double evaluation rounds (|diff| ~ 2^19)
    int wrong_sphere = 0, zero = 0, wrong_circle = 0;
    for (int t = 0; t < 3000; ++t) {
        double p[5][3];
        for (auto& q : p) {
            const auto& s3 = sphere[rng.below(sphere.size())];
            for (int k = 0; k < 3; ++k) q[k] = s3[static_cast<std::size_t>(k)] * scale;
        }
        if (t % 3 == 0) p[4][rng.below(3)] += static_cast<double>(static_cast<int>(rng.below(3)) - 1);
        if (orient3d_int(p[0], p[1], p[2], p[3]) == 0) continue;
        if (orient3d_int(p[0], p[1], p[2], p[3]) < 0)
            for (int k = 0; k < 3; ++k) std::swap(p[0][k], p[1][k]);
        const int exact = insphere_int(p[0], p[1], p[2], p[3], p[4]);
        REQUIRE(insphere(p[0], p[1], p[2], p[3], p[4]) == exact);
        zero += exact == 0;
        double det;
        detail::insphere_filter(p[0], p[1], p[2], p[3], p[4], det);
        wrong_sphere += -s(det) != exact ? 1 : 0;
        // incircle on the xy projection of points on the circle x^2 + y^2 = R2 (z = 0 slice) is done below
    }
    std::vector<std::array<double, 2>> circle;
    for (int x = -85; x <= 85; ++x) {
        const int y2 = 85 * 85 - x * x;
        const int y = static_cast<int>(std::lround(std::sqrt(static_cast<double>(y2))));
        if (y * y == y2) {
            circle.push_back({{double(x), double(y)}});
            if (y) circle.push_back({{double(x), double(-y)}});
        }
    }
    const double scale2 = 30011.0;
    for (int t = 0; t < 3000; ++t) {
        double p[4][2];
        for (auto& q : p) {
            const auto& c2 = circle[rng.below(circle.size())];
            q[0] = c2[0] * scale2;
            q[1] = c2[1] * scale2;
        }
        if (t % 3 == 0) p[3][rng.below(2)] += static_cast<double>(static_cast<int>(rng.below(3)) - 1);
        const int o = orient2d_int(p[0], p[1], p[2]);
        if (o == 0) continue;
        if (o < 0) std::swap(p[0], p[1]);
        const int exact = incircle_int(p[0], p[1], p[2], p[3]);
        REQUIRE(incircle(p[0], p[1], p[2], p[3]) == exact);
        double det;
        detail::incircle_filter(p[0], p[1], p[2], p[3], det);
        wrong_circle += s(det) != exact ? 1 : 0;
    }
    MESSAGE("insphere: " << zero << " exact zeros; plain double wrong on " << wrong_sphere << "; incircle plain wrong on "
                         << wrong_circle);
    CHECK(zero > 0);
    CHECK(wrong_sphere > 0);
    CHECK(wrong_circle > 0);
}

TEST_CASE("predicates: the semi-static and long double insphere filters never contradict the exact sign") {
    // Near-cospherical inputs: integer points on a sphere (scaled, +-1 jitter on the query: integer reference), and the
    // same points divided by 3 (rounded coordinates, as a library's v / r samples: expansion reference). A filter may
    // abstain; when it decides, its sign must be the exact one.
    loco::splitmix64 rng(loco_test::logged_seed(0x5eed, "semi-static / long double insphere filters"));
    const std::vector<std::array<double, 3>> sphere = integer_sphere_points(25);
    REQUIRE(sphere.size() > 20);
    int semi_decided = 0, double_decided = 0, long_decided = 0, cases = 0;
    for (int t = 0; t < 4000; ++t) {
        const bool rounded = (t & 1) != 0;
        double p[5][3];
        for (auto& q : p) {
            const auto& s3 = sphere[rng.below(sphere.size())];
            for (int k = 0; k < 3; ++k) {
                const double x = s3[static_cast<std::size_t>(k)];
                q[k] = rounded ? x / 3.0 : x * 3001.0;
            }
        }
        if (!rounded && t % 4 == 0) p[4][rng.below(3)] += static_cast<double>(static_cast<int>(rng.below(3)) - 1);
        const int o = rounded ? orient3d(p[0], p[1], p[2], p[3]) : orient3d_int(p[0], p[1], p[2], p[3]);
        if (o == 0) continue;
        if (o < 0)
            for (int k = 0; k < 3; ++k) std::swap(p[0][k], p[1][k]);
        double det = 0, permanent = 0;
        const bool by_double = detail::insphere_filter(p[0], p[1], p[2], p[3], p[4], det, &permanent);
        const int exact = rounded ? -detail::insphere_exact_shewchuk(p[0], p[1], p[2], p[3], p[4], permanent)
                                  : insphere_int(p[0], p[1], p[2], p[3], p[4]);
        ++cases;
        double_decided += by_double ? 1 : 0;
        if (detail::insphere_filter_semi(p[0], p[1], p[2], p[3], p[4], det)) {
            ++semi_decided;
            REQUIRE(-s(det) == exact);
        }
        int ls = 0;
        if (detail::insphere_filter_long(p[0], p[1], p[2], p[3], p[4], ls)) {
            ++long_decided;
            REQUIRE(-ls == exact);
        }
        REQUIRE(insphere(p[0], p[1], p[2], p[3], p[4]) == exact);
    }
    MESSAGE(cases << " cases: semi-static filter decided " << semi_decided << ", Shewchuk's double filter "
                  << double_decided << ", the long double filter " << long_decided);
    CHECK(semi_decided <= double_decided);  // looser by construction
    if (std::numeric_limits<long double>::digits > std::numeric_limits<double>::digits)
        CHECK(long_decided > double_decided);
}

TEST_CASE("predicates: non-representable differences take the general exact stage") {
    // Coordinates with very different magnitudes: a - e is not a double, the growable expansion stage decides.
    const double a[3] = {1e-20, 0, 0}, b[3] = {1, 1e-20, 0}, c[3] = {0, 1, 1e-20}, d[3] = {1e-20, 1e-20, 1};
    REQUIRE(orient3d(a, b, c, d) == 1);
    // e on the far side vs inside: decided consistently with a tiny offset from a vertex
    const double e_in[3] = {0.25 + 1e-30, 0.25, 0.25}, e_out[3] = {5, 5, 5 + 1e-25};
    CHECK(insphere(a, b, c, d, e_in) == 1);
    CHECK(insphere(a, b, c, d, e_out) == -1);
    // orient3d with points exactly coplanar but with non-representable differences: (x, y, 0) plane
    const double p0[3] = {1e-30, 3, 0}, p1[3] = {1e30, -1, 0}, p2[3] = {0.1, 1e-10, 0}, p3[3] = {7, 7, 0};
    CHECK(orient3d(p0, p1, p2, p3) == 0);
    const double p4[3] = {7, 7, 1e-300};
    CHECK(orient3d(p0, p1, p2, p4) == orient2d(p0, p1, p2));
}

TEST_CASE("predicates: symbolic perturbation breaks every tie consistently") {
    // Five cospherical points: exactly one answer per ordering of ids, and swapping two simplex vertices (which flips
    // the orientation, so is not allowed) is replaced by checking that the result depends only on the point set.
    const double a[3] = {1, 0, 0}, b[3] = {0, 1, 0}, c[3] = {0, 0, 1}, d[3] = {-1, 0, 0}, e[3] = {0, -1, 0};
    const double* p[5] = {a, b, c, d, e};
    REQUIRE(insphere(a, b, c, d, e) == 0);
    int ids[5] = {0, 1, 2, 3, 4};
    if (orient3d(a, b, c, d) < 0) std::swap(p[0], p[1]), std::swap(ids[0], ids[1]);
    const bool r1 = in_sphere_sos<3>(p, ids);
    // an even permutation of the simplex keeps its orientation and must keep the verdict
    const double* p2[5] = {p[1], p[2], p[0], p[3], p[4]};
    const int ids2[5] = {ids[1], ids[2], ids[0], ids[3], ids[4]};
    CHECK(in_sphere_sos<3>(p2, ids2) == r1);
    // the query with the largest id is lifted most: never in conflict when the tie is on its account
    CHECK_FALSE(r1);
    // 2D: four cocircular points
    const double q0[2] = {1, 0}, q1[2] = {0, 1}, q2[2] = {-1, 0}, q3[2] = {0, -1};
    const double* q[4] = {q0, q1, q2, q3};
    int qi[4] = {0, 1, 2, 3};
    REQUIRE(incircle(q0, q1, q2, q3) == 0);
    CHECK_FALSE(in_sphere_sos<2>(q, qi));
    int qi2[4] = {3, 2, 1, 0};  // the query has the smallest perturbation: the simplex vertex lifted most decides
    const bool r2 = in_sphere_sos<2>(q, qi2);
    const double* qr[4] = {q1, q2, q0, q3};
    int qi3[4] = {2, 1, 3, 0};
    CHECK(in_sphere_sos<2>(qr, qi3) == r2);
}

TEST_CASE_TEMPLATE("predicates: float inputs are promoted exactly", Scalar, float, double) {
    const std::array<Scalar, 3> a{{Scalar(0.1), Scalar(0.2), Scalar(0.3)}}, b{{Scalar(1.1), Scalar(0.2), Scalar(0.3)}};
    const std::array<Scalar, 3> c{{Scalar(0.1), Scalar(1.2), Scalar(0.3)}}, d{{Scalar(0.1), Scalar(0.2), Scalar(1.3)}};
    CHECK(orient3d(a, b, c, d) == 1);
    const std::array<Scalar, 3> mid{{Scalar(0.6), Scalar(0.7), Scalar(0.3)}};  // on the segment b-c? coplanar with a,b,c
    const int o = orient3d(a, b, c, mid);
    const double pa[3] = {double(a[0]), double(a[1]), double(a[2])}, pb[3] = {double(b[0]), double(b[1]), double(b[2])};
    const double pc[3] = {double(c[0]), double(c[1]), double(c[2])}, pm[3] = {double(mid[0]), double(mid[1]), double(mid[2])};
    CHECK(o == orient3d(pa, pb, pc, pm));
    CHECK(o == 0);  // all four have the same z
}

#if defined(LOCO_GEOMETRY_FIXED_STAGE)
TEST_CASE("predicates: the fixed-point exact stage agrees with the expansion stages on every tier") {
    // Integer points on the sphere x^2 + y^2 + z^2 = 85^2 (exactly cospherical), then scaled by a power of two,
    // shifted by a multiple of that power and sometimes nudged by one unit of it, or by 1/3 (full mantissas); the
    // fixed stage (int64 / int128 / multi-limb tiers by the size of the differences) must give the sign of the
    // independent expansion-arithmetic stages (Shewchuk) on every call it accepts.
    loco::splitmix64 rng(loco_test::logged_seed(0x51ed, "fixed stage vs expansions"));
    const std::vector<std::array<double, 3>> sphere = integer_sphere_points(85);
    int accepted[3] = {0, 0, 0}, rejected = 0, zeros = 0, nonzero = 0, o3_zero = 0;
    for (int t = 0; t < 6000; ++t) {
        const int tier = t % 3;
        // tier 0: plain integers (int64 path); 1: times 3001 (|d| ~ 2^19: int128); 2: times an odd 40-bit integer and
        // a power of two, offset by up to 2^52 units (|d| up to 2^61: multi-limb).
        const double mul = tier == 0 ? 1.0 : tier == 1 ? 3001.0 : static_cast<double>((rng.next() >> 24) | 1u);
        const double pw = std::ldexp(1.0, static_cast<int>(rng.below(81)) - 40);
        const double off = tier == 2 ? static_cast<double>(rng.next() >> 12) : static_cast<double>(rng.below(1000));
        double p[5][3];
        for (auto& q : p) {
            const auto& s3 = sphere[rng.below(sphere.size())];
            for (int k = 0; k < 3; ++k) q[k] = (s3[static_cast<std::size_t>(k)] * mul + off) * pw;
        }
        const int nudge = static_cast<int>(rng.below(4));
        if (nudge == 1) p[4][rng.below(3)] += pw * static_cast<double>(static_cast<int>(rng.below(3)) - 1);
        if (nudge == 2) p[4][rng.below(3)] = p[4][0] / 3.0;  // a full mantissa
        if (nudge == 3)
            for (int k = 0; k < 3; ++k) p[3][k] = p[0][k] + (p[1][k] - p[0][k]) * 0.5 + (p[2][k] - p[0][k]) * 0.25;
        for (auto& q : p)
            for (double& v : q) REQUIRE(std::isfinite(v));
        bool ok = false;
        const int fs = detail::insphere_fixed_shewchuk(p[0], p[1], p[2], p[3], p[4], ok);
        double det = 0, permanent = 0;
        detail::insphere_filter(p[0], p[1], p[2], p[3], p[4], det, &permanent);
        if (!ok) {
            ++rejected;
            continue;
        }
        ++accepted[tier];
        REQUIRE(fs == detail::insphere_exact_shewchuk(p[0], p[1], p[2], p[3], p[4], permanent));
        zeros += fs == 0;
        nonzero += fs != 0;
        bool ok3 = false;
        const int f3 = detail::orient3d_fixed_shewchuk(p[0], p[1], p[2], p[3], ok3);
        REQUIRE(ok3);
        REQUIRE(f3 == detail::orient3d_exact_shewchuk(p[0], p[1], p[2], p[3]));
        o3_zero += f3 == 0;
        if (tier < 2) {  // integer-valued: also against the 128-bit reference
            double ip[5][3];
            for (int i = 0; i < 5; ++i)
                for (int k = 0; k < 3; ++k) ip[i][k] = p[i][k] / pw;
            bool integral = true;
            for (auto& q : ip)
                for (double v : q) integral = integral && v == std::floor(v) && std::fabs(v) < 1e6;
            if (integral) {
                CHECK(orient3d_int(ip[0], ip[1], ip[2], ip[3]) == -f3);
                if (orient3d_int(ip[0], ip[1], ip[2], ip[3]) > 0)
                    CHECK(insphere_int(ip[0], ip[1], ip[2], ip[3], ip[4]) == -fs);
            }
        }
    }
    MESSAGE("fixed stage: accepted " << accepted[0] << " / " << accepted[1] << " / " << accepted[2] << ", rejected "
                                     << rejected << ", zero " << zeros << ", non-zero " << nonzero
                                     << ", coplanar " << o3_zero);
    CHECK(accepted[0] > 1000);
    CHECK(accepted[1] > 1000);
    CHECK(accepted[2] > 1000);
    CHECK(zeros > 100);
    CHECK(nonzero > 100);
    CHECK(o3_zero > 100);
    // Coordinates spanning more than 61 binary orders: the fixed stage declines (the expansion stages decide).
    const double a[3] = {1e-20, 0, 0}, b[3] = {1, 1e-20, 0}, c[3] = {0, 1, 1e-20}, d[3] = {1e-20, 1e-20, 1},
                 e[3] = {0.25, 0.25, 0.25};
    bool ok = true;
    detail::insphere_fixed_shewchuk(a, b, c, d, e, ok);
    CHECK_FALSE(ok);
    detail::orient3d_fixed_shewchuk(a, b, c, d, ok);
    CHECK_FALSE(ok);
    const double sub[3] = {1e-310, 0, 0};  // subnormal
    detail::orient3d_fixed_shewchuk(sub, b, c, d, ok);
    CHECK_FALSE(ok);
}
#endif
