// runtime/foot_lock.hpp: the fast path (runtime/detail/foot_lock_fast.hpp, apply() where lane vectors exist) against
// the scalar reference (chain forward kinematics with std::sin/std::cos, skeleton/kinematics.hpp's two_bone_ik, Euler
// angles with the C library's asin/atan2) over long walks with mixed commands, float and double.
//
// Every frame both paths start from the same state and the same animated pose; their new channels must agree within a
// tolerance derived from the fast path's error bounds (the error model below), their decisions (modes, releases)
// must be the same, and wrong fast paths (a solution one frame late; in double, one computed in half precision) fail
// the check.
#include <loco/runtime/foot_lock.hpp>

#include <loco/offline/library_builder.hpp>
#include <loco/runtime/control_space.hpp>
#include <loco/runtime/controller.hpp>

#include "support/clip_library.hpp"
#include "support/quality_fixture.hpp"
#include "support/test_support.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

namespace {

// Error model (eps: the Scalar's machine epsilon; all bounds to first order in eps).
//   sin/cos: the fast polynomials are within 2 eps of the exact values (test_foot_lock.cpp checks it), the C library
//     within 1 eps, so an elementary rotation's cosine and sine differ by at most 3 eps each between the paths.
//     Post-multiplying a rotation by it, (a, b) -> (c a + s b, c b - s a) with a^2 + b^2 <= 1, changes the entries
//     by at most sqrt(2) 3 eps from the cosine and sine, plus the rounding of the two products and the sum in each
//     path (2 eps per path): k_rot = 3 sqrt(2) + 4 < 9 eps per elementary rotation. Rotations preserve the error
//     of what they multiply, so after the n elementary rotations of the chain root -> ankle the world rotations
//     differ by e_R <= (9 n + 6) eps per entry (the 6: the root quaternion's matrix, three roundings per entry in
//     each path).
//   positions: p_k = p_(k-1) + R_(k-1) t_k, so the points differ by e_p <= (e_R sqrt(3) + 3 eps) L + 2 eps |p|, L
//     the summed length of the offsets hip's parent -> toe, |p| the largest world coordinate (the rounding of the
//     sums at the walker's distance from the origin, in each path).
//   IK: the new thigh direction is fixed by the target and the knee's height h off the hip-target line; a point
//     error e_p turns the bones by at most e_p / h (the law of cosines: dx/dh = x/h <= l1/h, the direction error
//     of a vector of length >= h), each delta rotation by twice that (the thigh's, then the shin's onto its new
//     direction), plus the rounding of the Rodrigues and quaternion formulas (16 eps in all for the two deltas of
//     either path): e_IK <= 4 e_p / h + 16 eps.
//   Euler angles: A^T B's entries differ by e_L <= 2 e_R + e_IK + 6 eps (three-term dot products, both paths);
//     the middle angle b = atan2(sin b, cos b) moves by at most e_L / 1 and the outer ones by e_L / |cos b| (their
//     atan2 arguments have length |cos b|); the reference's asin adds e_L / |cos b| to the middle angle as well.
//     (The root's rotation channels are not in the chain: its rotation is the step's root transform.)
//     The fast atan2 is within 4 eps (tested), the C library's within 1 eps; the angle's branch offset n + delta
//     adds the rounding of |n| + pi.
//   So per channel: tol = (e_L / |cos b| + 5 eps + eps (|n| + pi)), with b the joint's middle angle.
struct error_model {
    int rotations = 0;     // elementary rotations root -> ankle
    double length = 0;     // summed offset lengths root -> toe (m)
    double eps = 0;
    double rotation() const { return (9.0 * rotations + 6.0) * eps; }
    double position(double world) const { return (rotation() * std::sqrt(3.0) + 3.0 * eps) * length + 2.0 * eps * world; }
    // h: the knee's height off the hip-ankle line (m), b: the joint's middle angle, angle: the channel's value (rad),
    // world: the largest world coordinate of the leg's points (m).
    double channel(double h, double cos_b, double angle, double world) const {
        const double e_r = rotation();
        const double e_p = position(world);
        const double e_ik = 4.0 * e_p / h + 16.0 * eps;
        const double e_l = 2.0 * e_r + e_ik + 6.0 * eps;
        return e_l / std::max(std::abs(cos_b), 1e-3) + 5.0 * eps + eps * (std::abs(angle) + 3.14159265358979323846);
    }
};

struct fast_walk_segment {
    double t, v, omega, v_lateral;
};
// 50 s: straight, curves both ways, side steps, diagonals, slow and fast, abrupt changes.
const std::vector<fast_walk_segment> k_fast_walk = {
    {0, 1.0, 0, 0},    {3, 0.3, 0, 0.3},    {5, 1.3, 0.6, 0},    {7, 0.8, -0.4, 0},   {9, 1.4, 0, 0},
    {12, 0.6, 0.3, -0.2}, {16, 1.1, -0.7, 0}, {20, 0.2, 0, -0.3}, {24, 1.4, 0.5, 0.1}, {28, 0.9, 0, 0.4},
    {33, 1.2, -0.2, -0.1}, {38, 0.5, 0.6, 0}, {44, 1.0, 0, 0}};

template <class Scalar>
struct fast_vs_reference {
    std::size_t frames = 0, solved = 0, paired = 0, flips = 0, compared = 0;
    std::size_t lifted = 0;    // leg-frames of a free foot raised by the swing clearance lift
    double worst_ratio = 0;    // max |fast - reference| / tol over the channels of solved legs
    double worst_abs = 0;      // rad
    double worst_anchor = 0;   // m
    double worst_anchor_tol = 0;
    double min_tol = 1e300, max_tol = 0;
    // Wrong fast paths, which the check must reject: one frame late (the previous frame's solution of a leg solved
    // in both frames), and half precision (the fast result rounded to half the Scalar's mantissa bits).
    double late_ratio = 0, half_ratio = 0;
};

template <class Scalar, class Fixture>
fast_vs_reference<Scalar> compare_paths(const Fixture& fx, double seconds) {
    using access = loco::detail::foot_lock_access;
    using path = loco::detail::foot_lock_path;
    using vec3 = typename loco::scalar_traits<Scalar>::vec3;
    fast_vs_reference<Scalar> out;
    const loco::skeleton& sk = fx.lib.skeleton().hierarchy;
    const loco::semantic_map map = loco::auto_semantic_map(sk);
    error_model em[2];
    int leg_joints[2][3];
    for (int side = 0; side < 2; ++side) {
        const loco::semantic_role hip = side == 0 ? loco::semantic_role::left_hip : loco::semantic_role::right_hip;
        const int h = map.joint(hip), k = sk.parent(map.joint(side == 0 ? loco::semantic_role::left_ankle
                                                                       : loco::semantic_role::right_ankle));
        const int a = map.joint(side == 0 ? loco::semantic_role::left_ankle : loco::semantic_role::right_ankle);
        const int toe = map.joint(side == 0 ? loco::semantic_role::left_toe : loco::semantic_role::right_toe);
        leg_joints[side][0] = h;
        leg_joints[side][1] = k;
        leg_joints[side][2] = a;
        em[side].eps = static_cast<double>(std::numeric_limits<Scalar>::epsilon());
        em[side].length = sk.offset(toe).norm();
        for (int j = a; sk.parent(j) >= 0; j = sk.parent(j)) {
            em[side].rotations += sk.rotation_count(j);
            em[side].length += sk.offset(j).norm();
        }
    }
    loco::controller_context<Scalar> ctx;
    REQUIRE(fx.ctrl->resize(ctx));
    loco::foot_lock_state<Scalar> st;
    std::vector<Scalar> ch(fx.lib.dof_count(), Scalar(0)), fast, ref, previous;
    bool was_solved[2] = {false, false};
    loco::root_transform<Scalar> root;
    const double fps = 60;
    const Scalar dt = static_cast<Scalar>(1 / fps);
    const auto frames = static_cast<std::size_t>(seconds * fps);
    for (std::size_t f = 0; f < frames; ++f) {
        const double t = static_cast<double>(f) / fps;
        fast_walk_segment c = k_fast_walk.front();
        for (const auto& s : k_fast_walk)
            if (s.t <= t) c = s;
        const auto rep = fx.ctrl->step(ctx, dt, {{Scalar(c.v), Scalar(c.omega), Scalar(c.v_lateral)}}, loco::span<Scalar>(ch), root);
        fast = ref = ch;
        loco::foot_lock_state<Scalar> sf = st, sr = st;
        const auto rf = access::apply_path<path::automatic>(*fx.lock, sf, rep.blend, rep.phase, dt, root, loco::span<Scalar>(fast));
        const auto rr = access::apply_path<path::reference>(*fx.lock, sr, rep.blend, rep.phase, dt, root, loco::span<Scalar>(ref));
        ++out.frames;
        out.paired += rf.paired ? 1 : 0;
        CHECK_FALSE(rr.paired);
        bool same = true;
        for (std::size_t si = 0; si < 2; ++si)
            same = same && rf.mode[si] == rr.mode[si] && rf.released[si] == rr.released[si] && rf.stance[si] == rr.stance[si] &&
                   sf.feet[si].toe_support == sr.feet[si].toe_support && (rf.lift[si] > 0) == (rr.lift[si] > 0);
        if (!same) {
            ++out.flips;  // a threshold met within round-off: both decisions are right
            st = sr;
            was_solved[0] = was_solved[1] = false;
            continue;
        }
        // Channels other than the legs' rotations: untouched by both.
        std::vector<bool> leg_dof(ch.size(), false);
        for (int side = 0; side < 2; ++side)
            for (int j : leg_joints[side])
                for (int i = 0; i < 3; ++i) leg_dof[static_cast<std::size_t>(sk.rotation_dof(j, i))] = true;
        for (std::size_t i = 0; i < ch.size(); ++i)
            if (!leg_dof[i]) REQUIRE(fast[i] == ref[i]);
        for (int side = 0; side < 2; ++side) {
            const auto s = static_cast<std::size_t>(side);
            const bool late = was_solved[s];
            const bool moved = rr.mode[s] != loco::foot_lock_mode::free || rr.lift[s] > 0;  // locked, fading or lifted
            was_solved[s] = moved;
            if (moved && rr.mode[s] == loco::foot_lock_mode::free) ++out.lifted;
            if (!moved) {
                for (int j : leg_joints[side])
                    for (int i = 0; i < 3; ++i) {
                        const auto dof = static_cast<std::size_t>(sk.rotation_dof(j, i));
                        REQUIRE(fast[dof] == ch[dof]);  // a free leg is left as animated by both
                        REQUIRE(ref[dof] == ch[dof]);
                    }
                continue;
            }
            ++out.solved;
            // The knee's height off the hip-ankle line after the lock (the IK's conditioning), from the reference pose.
            const auto p = fx.lock->foot_points(side, root, loco::span<const Scalar>(ref));
            const vec3 ha = p.ankle - p.hip;
            const double h = static_cast<double>((p.knee - p.hip).cross(ha).norm() / std::max(ha.norm(), Scalar(1e-9)));
            double world = 0;
            for (const vec3* q : {&p.hip, &p.knee, &p.ankle, &p.toe, &p.heel})
                world = std::max(world, static_cast<double>(q->cwiseAbs().maxCoeff()));
            for (int j : leg_joints[side]) {
                const double b = static_cast<double>(ref[static_cast<std::size_t>(sk.rotation_dof(j, 1))]);
                for (int i = 0; i < 3; ++i) {
                    const auto dof = static_cast<std::size_t>(sk.rotation_dof(j, i));
                    const double tol = em[side].channel(h, std::cos(b), static_cast<double>(ref[dof]), world);
                    const double diff = std::abs(static_cast<double>(fast[dof]) - static_cast<double>(ref[dof]));
                    if (late)
                        out.late_ratio = std::max(out.late_ratio, std::abs(static_cast<double>(previous[dof]) -
                                                                            static_cast<double>(ref[dof])) / tol);
                    int exponent = 0;
                    const double mantissa = std::frexp(static_cast<double>(fast[dof]), &exponent);
                    const double half_bits = std::ldexp(1.0, std::numeric_limits<Scalar>::digits / 2);
                    const double half = std::ldexp(std::round(mantissa * half_bits) / half_bits, exponent);
                    out.half_ratio = std::max(out.half_ratio, std::abs(half - static_cast<double>(ref[dof])) / tol);
                    out.worst_ratio = std::max(out.worst_ratio, diff / tol);
                    out.worst_abs = std::max(out.worst_abs, diff);
                    out.min_tol = std::min(out.min_tol, tol);
                    out.max_tol = std::max(out.max_tol, tol);
                    ++out.compared;
                }
            }
            // The anchors (support points recorded from the paths' own forward kinematics): within e_p.
            const double e_p = em[side].position(world);
            for (int k = 0; k < 3; ++k) {
                out.worst_anchor = std::max(out.worst_anchor, std::abs(static_cast<double>(sf.feet[s].anchor[k]) -
                                                                       static_cast<double>(sr.feet[s].anchor[k])));
                out.worst_anchor_tol = std::max(out.worst_anchor_tol, e_p + em[side].eps * 4 *
                                                                              std::abs(static_cast<double>(sr.feet[s].anchor[k])));
            }
        }
        st = sr;
        previous = fast;
    }
    return out;
}

// A library, its control space, a controller and the foot lock from real clips of one skeleton.
template <class Scalar>
struct fast_mocap_fixture {
    std::vector<loco::motion_clip> clips;
    loco::motion_library<Scalar> lib;
    std::unique_ptr<loco::control_space<Scalar>> space;
    std::unique_ptr<loco::controller<Scalar>> ctrl;
    std::unique_ptr<loco::foot_lock<Scalar>> lock;
    explicit fast_mocap_fixture(const std::vector<std::string>& files) {
        auto read = loco_test::read_as_tool(files);
        clips = std::move(read.clips);
        const std::vector<double>& first = read.first_time;
        std::vector<loco::offline::builder_clip> in;
        for (std::size_t i = 0; i < files.size(); ++i) {
            loco::offline::builder_clip b;
            b.name = files[i];
            b.clip = &clips[i];
            b.first_time = first[i];
            in.push_back(b);
        }
        auto l = loco::offline::build_library<Scalar>(in);
        REQUIRE_MESSAGE(l.ok(), l.err().to_string());
        lib = std::move(l).value();
        auto sp = loco::control_space<Scalar>::build(lib);
        REQUIRE_MESSAGE(sp.ok(), sp.err().to_string());
        space = std::make_unique<loco::control_space<Scalar>>(std::move(sp).value());
        ctrl = std::make_unique<loco::controller<Scalar>>(lib, *space);
        auto fl = loco::foot_lock<Scalar>::create(lib);
        REQUIRE_MESSAGE(fl.ok(), fl.err().to_string());
        lock = std::make_unique<loco::foot_lock<Scalar>>(std::move(fl).value());
    }
};

template <class Scalar>
void check_paths(const fast_vs_reference<Scalar>& r, const std::string& what) {
    MESSAGE(what << ": " << r.frames << " frames, " << r.solved << " leg-frames solved (" << r.lifted << " lifted in swing, " << r.paired
                 << " frames side by side), " << r.flips << " decision flips; worst |fast - reference| " << r.worst_abs
                 << " rad = " << r.worst_ratio << " of the derived tolerance (" << r.min_tol << " to " << r.max_tol
                 << " rad); anchors " << r.worst_anchor << " m (bound " << r.worst_anchor_tol << "); wrong paths: one frame late "
                 << r.late_ratio << " x tol, half precision " << r.half_ratio << " x tol");
    CHECK(r.solved > r.frames / 2);     // the comparison is not vacuous: most frames have a locked or fading leg
    CHECK(r.flips * 1000 <= r.frames);  // a decision differs only where a threshold is met within round-off
    CHECK(r.worst_ratio <= 1.0);
    CHECK(r.worst_anchor <= r.worst_anchor_tol);
#if defined(LOCO_LANE_VECTORS)
    // The check rejects wrong fast paths: a solution one frame late, and (double) one computed in half precision.
    CHECK(r.late_ratio > 1.0);
    if (std::is_same<Scalar, double>::value) CHECK(r.half_ratio > 1.0);
    CHECK(r.worst_abs > 0);  // the fast path is in use (its round-off differs from the reference's)
#else
    CHECK(r.worst_abs == 0);  // no lane vectors: apply() is the reference
#endif
}

}  // namespace

TEST_CASE_TEMPLATE("foot lock: the fast path agrees with the scalar reference over long walks (synthetic library)", Scalar,
                   float, double) {
    loco_test::quality_fixture<Scalar> fx;
    const auto r = compare_paths<Scalar>(fx, 50.0);
    check_paths(r, "synthetic");
#if defined(LOCO_LANE_VECTORS)
    CHECK(r.paired > r.frames / 4);  // the paired path is exercised
#endif
    // A swing clearance above the walker's toe through part of every swing: lifted free legs on both paths.
    loco::foot_lock_options<Scalar> fo;
    fo.swing_clearance = Scalar(0.09);
    loco_test::quality_fixture<Scalar> lifted({}, fo);
    const auto rl = compare_paths<Scalar>(lifted, 50.0);
    check_paths(rl, "synthetic, swing clearance 9 cm");
    CHECK(rl.lifted > rl.frames / 10);
}

TEST_CASE_TEMPLATE("foot lock: the fast path agrees with the scalar reference over long walks (real clips)", Scalar, float,
                   double) {
    LOCO_REQUIRE_MOCAP(dir);
    // CMU (31 joints): a joint with rotation channels between the root and each hip, both legs side by side.
    {
        fast_mocap_fixture<Scalar> fx({dir + "/cmu_cgspeed/07_01.bvh", dir + "/cmu_cgspeed/07_03.bvh",
                                       dir + "/cmu_cgspeed/07_04.bvh", dir + "/cmu_cgspeed/07_10.bvh"});
        const auto r = compare_paths<Scalar>(fx, 50.0);
        check_paths(r, "CMU");
#if defined(LOCO_LANE_VECTORS)
        CHECK(loco::detail::foot_lock_access::paired(*fx.lock));
        CHECK(r.paired > r.frames / 4);
#endif
    }
    // Bandai (22 joints): legs whose chains differ, one leg after the other.
    {
        const std::string b = dir + "/bandai_normal/dataset-2_";
        fast_mocap_fixture<Scalar> fx({b + "walk_normal_001.bvh", b + "walk_normal_002.bvh", b + "walk-turn-left_normal_001.bvh",
                                       b + "walk-turn-left_normal_002.bvh", b + "walk-turn-right_normal_001.bvh",
                                       b + "walk-turn-right_normal_002.bvh"});
        const auto r = compare_paths<Scalar>(fx, 50.0);
        check_paths(r, "Bandai");
        CHECK_FALSE(loco::detail::foot_lock_access::paired(*fx.lock));
        CHECK(r.paired == 0);
    }
}

namespace {

// The swing's progress and the lift's height of both feet at phase u, on the reference's path and on the fast path's
// (its cache in `cached`, kept across calls): the same bits, or `what` fails.
template <class Scalar>
void check_swing_same(const loco::foot_lock<Scalar>& fl, loco::foot_lock_state<Scalar>& cached,
                      const loco::blend_weights<Scalar>& b, Scalar u, int& swinging, const char* what) {
    for (int foot = 0; foot < 2; ++foot) {
        Scalar ref[4], fast[4];
        const bool r = loco::detail::foot_lock_access::swing<Scalar>(fl, nullptr, b, foot, u, ref);
        const bool f = loco::detail::foot_lock_access::swing<Scalar>(fl, &cached, b, foot, u, fast);
        swinging += r ? 1 : 0;
        const bool same = r == f && std::memcmp(ref, fast, sizeof ref) == 0;
        if (!same)
            FAIL_CHECK(std::string(what) << ", foot " << foot << ", u " << u << ": reference " << r << " (" << ref[0] << ", " << ref[1]
                            << ", " << ref[2] << ", " << ref[3] << "), fast " << f << " (" << fast[0] << ", " << fast[1]
                            << ", " << fast[2] << ", " << fast[3] << ")");
    }
}

}  // namespace

TEST_CASE_TEMPLATE("foot lock: the fast path's cached swing structure gives the reference's swing, bit for bit", Scalar,
                   float, double) {
    loco_test::quality_fixture<Scalar> fx;
    const loco::foot_lock<Scalar>& fl = *fx.lock;
    const std::size_t samples = fx.lib.sample_count();
    std::size_t steady = 0;
    for (std::size_t i = 0; i < samples; ++i) steady += loco::steady_sample(fx.lib.sample(i)) ? 1 : 0;
    MESSAGE("synthetic library: " << samples << " samples, " << steady << " standing");
    int swinging = 0, refills = 0;
    // A controller walk that speeds up, turns, side-steps and stands: the blend's samples change now and then, the
    // cache is kept in between (as a controller context keeps it).
    {
        loco::controller_context<Scalar> ctx;
        REQUIRE(fx.ctrl->resize(ctx));
        std::vector<Scalar> ch(fx.lib.dof_count());
        loco::root_transform<Scalar> root;
        loco::foot_lock_state<Scalar> cached;
        std::uint64_t owner = 0;
        int count = -1, s0 = -1, s1 = -1, s2 = -1, s3 = -1;
        const int frames = 60 * 120;
        for (int i = 0; i < frames; ++i) {
            const double t = i / 60.0;
            double v = 0.8 + 0.7 * std::sin(0.21 * t) + 0.2 * std::sin(1.3 * t);
            if (std::sin(0.3 * t) > 0.8) v = 0;
            const std::array<Scalar, 3> in{{Scalar(v), Scalar(0.5 * std::sin(0.13 * t)), Scalar(0.15 * std::sin(0.31 * t))}};
            const auto rep = fx.ctrl->step(ctx, Scalar(1) / Scalar(60), in, loco::span<Scalar>(ch), root);
            check_swing_same(fl, cached, rep.blend, rep.phase, swinging, "walk");
            const auto& c = cached.swing;
            if (c.owner != owner || c.count != count || c.samples[0] != s0 || c.samples[1] != s1 || c.samples[2] != s2 ||
                c.samples[3] != s3)
                ++refills;
            owner = c.owner;
            count = c.count;
            s0 = c.samples[0];
            s1 = c.samples[1];
            s2 = c.samples[2];
            s3 = c.samples[3];
        }
        MESSAGE("walk: " << frames << " frames, " << refills << " cache refills, " << swinging << " foot-frames with a swing");
        CHECK(refills > 10);            // the blend's samples change, and the cache follows them
        CHECK(refills * 4 < frames);    // and it is kept in between
        CHECK(swinging > frames / 2);   // the comparison is not vacuous: most frames find a swing
    }
    // Random blends of the library's samples (invalid and repeated ones, zero and negative weights, one to four
    // samples), each at random phases and at its own contact boundaries, the cache kept from blend to blend.
    {
        std::uint64_t seed = 0x9e3779b97f4a7c15ull;
        const auto next = [&seed]() {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            return seed;
        };
        const auto unit = [&next]() { return static_cast<double>(next() >> 11) / 9007199254740992.0; };
        loco::foot_lock_state<Scalar> cached;
        int random_swinging = 0;
        for (int trial = 0; trial < 4000; ++trial) {
            loco::blend_weights<Scalar> b;
            b.count = 1 + static_cast<int>(next() % 4);
            for (int k = 0; k < b.count; ++k) {
                const auto q = static_cast<std::size_t>(k);
                const std::uint64_t r = next() % 20;
                b.samples[q] = r == 0 ? -1 : (r == 1 ? static_cast<int>(samples) : static_cast<int>(next() % samples));
                const std::uint64_t w = next() % 10;
                b.weights[q] = w == 0 ? Scalar(0) : (w == 1 ? Scalar(-0.05) : Scalar(unit()));
            }
            for (int rep = 0; rep < 6; ++rep) {
                Scalar u = Scalar(unit());
                if (rep >= 3 && b.samples[0] >= 0 && static_cast<std::size_t>(b.samples[0]) < samples) {
                    const auto& contacts = fx.lib.sample(static_cast<std::size_t>(b.samples[0])).contacts[static_cast<std::size_t>(rep % 2)];
                    if (!contacts.empty()) u = rep == 3 ? contacts.front().start : contacts.front().end;
                }
                check_swing_same(fl, cached, b, u, random_swinging, "random blend");
                // The weights change while the samples stay: the cache is kept.
                for (int k = 0; k < b.count; ++k)
                    if (b.weights[static_cast<std::size_t>(k)] > Scalar(0))
                        b.weights[static_cast<std::size_t>(k)] = Scalar(0.001) + Scalar(unit());
            }
        }
        MESSAGE("random blends: " << random_swinging << " foot-frames with a swing");
        CHECK(random_swinging > 4000);
    }
    // A state carried over to another foot lock (another create(), here with a contact threshold of its own) is
    // refilled for it.
    {
        loco::foot_lock_options<Scalar> fo;
        fo.contact_threshold = Scalar(0.3);
        auto other = loco::foot_lock<Scalar>::create(fx.lib, fo);
        REQUIRE(other.ok());
        loco::foot_lock_state<Scalar> cached;
        loco::blend_weights<Scalar> b;
        b.count = 2;
        b.samples[0] = 0;
        b.samples[1] = static_cast<int>(samples / 2);
        b.weights[0] = Scalar(0.6);
        b.weights[1] = Scalar(0.4);
        int n = 0;
        check_swing_same(fl, cached, b, Scalar(0.3), n, "first foot lock");
        const std::uint64_t first = cached.swing.owner;
        check_swing_same(other.value(), cached, b, Scalar(0.3), n, "second foot lock");
        CHECK(cached.swing.owner != first);
    }
}
