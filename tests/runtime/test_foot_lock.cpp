// runtime/foot_lock.hpp: the locked foot holds still, nothing jumps at lock or release, out-of-reach targets release
// the lock instead of stretching the leg, only leg channels change (apply() allocating nothing: test_foot_lock_alloc).
#include <loco/runtime/foot_lock.hpp>

#include "support/quality_fixture.hpp"
#include "support/test_support.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <type_traits>
#include <vector>

namespace {

using loco_test::quality_fixture;

// One walk through the controller with the foot lock applied after every step (the integration of foot_lock.hpp's
// header), keeping for every frame the pose without and with the lock.
template <class Scalar>
struct locked_run {
    std::vector<std::vector<Scalar>> off, on;  // rows (joint channels; root channels not written)
    std::vector<loco::root_transform<Scalar>> root;
    std::vector<loco::foot_lock_report<Scalar>> report;
    std::vector<loco::foot_lock_state<Scalar>> state;  // after the frame
    std::vector<std::array<bool, 2>> stance_ref;       // gait_stance() (the reference stance test)
    std::vector<double> phase;                         // the phase given to apply()
    std::vector<double> steady_weight;                 // the weight of the blend's steady samples (steady_sample)
};

struct segment {
    double t, v, omega, v_lateral;
};

// A walker at 1 m/s (60 steps/s, the foot lock of `fx` applied by hand after each step), walked until one of its feet
// (`side`) is locked.
template <class Scalar>
struct fl_walk_to_lock {
    loco::controller_context<Scalar> ctx;
    loco::foot_lock_state<Scalar> fls;
    std::vector<Scalar> ch;
    loco::root_transform<Scalar> root;
    Scalar dt = Scalar(1) / Scalar(60);
    int side = -1;

    explicit fl_walk_to_lock(const quality_fixture<Scalar>& fx) : ch(fx.lib.dof_count(), Scalar(0)) {
        REQUIRE(fx.ctrl->resize(ctx));
        for (int f = 0; f < 300 && side < 0; ++f) {
            const auto rep = fx.ctrl->step(ctx, dt, {{Scalar(1), Scalar(0), Scalar(0)}}, loco::span<Scalar>(ch), root);
            fx.lock->apply(fls, rep.blend, rep.phase, dt, root, loco::span<Scalar>(ch));
            for (int s = 0; s < 2; ++s)
                if (fls.feet[static_cast<std::size_t>(s)].mode == loco::foot_lock_mode::locked) side = s;
        }
        REQUIRE(side >= 0);
    }
};

template <class Scalar>
locked_run<Scalar> run_locked(const quality_fixture<Scalar>& fx, const std::vector<segment>& cmds, double seconds,
                              double fps = 60) {
    locked_run<Scalar> r;
    loco::controller_context<Scalar> ctx;
    REQUIRE(fx.ctrl->resize(ctx));
    loco::foot_lock_state<Scalar> fls;
    std::vector<Scalar> ch(fx.lib.dof_count(), Scalar(0));
    loco::root_transform<Scalar> root;
    const Scalar dt = static_cast<Scalar>(1 / fps);
    const auto frames = static_cast<std::size_t>(seconds * fps);
    for (std::size_t f = 0; f < frames; ++f) {
        const double t = static_cast<double>(f) / fps;
        segment c = cmds.front();
        for (const auto& s : cmds)
            if (s.t <= t) c = s;
        const auto rep = fx.ctrl->step(ctx, dt, {{Scalar(c.v), Scalar(c.omega), Scalar(c.v_lateral)}}, loco::span<Scalar>(ch), root);
        r.off.push_back(ch);
        const Scalar thr = fx.lock->options().contact_threshold;
        r.stance_ref.push_back({{loco::gait_stance(fx.lib, rep.blend, 0, rep.phase, thr),
                                 loco::gait_stance(fx.lib, rep.blend, 1, rep.phase, thr)}});
        r.phase.push_back(static_cast<double>(rep.phase));
        double steady = 0;
        for (int i = 0; i < rep.blend.count; ++i)
            if (loco::steady_sample(fx.lib.sample(static_cast<std::size_t>(rep.blend.samples[static_cast<std::size_t>(i)]))))
                steady += static_cast<double>(rep.blend.weights[static_cast<std::size_t>(i)]);
        r.steady_weight.push_back(steady);
        r.report.push_back(fx.lock->apply(fls, rep.blend, rep.phase, dt, root, loco::span<Scalar>(ch)));
        r.on.push_back(ch);
        r.root.push_back(root);
        r.state.push_back(fls);
    }
    return r;
}

template <class Scalar>
typename loco::foot_lock<Scalar>::leg_points points(const quality_fixture<Scalar>& fx, const locked_run<Scalar>& r,
                                                    std::size_t f, int side, bool locked) {
    return fx.lock->foot_points(side, r.root[f], loco::span<const Scalar>(locked ? r.on[f] : r.off[f]));
}

template <class V>
double hdist(const V& a, const V& b) {
    return std::hypot(static_cast<double>(a.x() - b.x()), static_cast<double>(a.y() - b.y()));
}

const std::vector<segment> k_mixed = {{0, 1.0, 0, 0}, {3, 0.3, 0, 0.3}, {5, 1.3, 0.6, 0}, {7, 0.8, -0.4, 0}, {9, 1.4, 0, 0}};

}  // namespace

TEST_CASE_TEMPLATE("foot lock: the locked foot holds still during stance", Scalar, float, double) {
    quality_fixture<Scalar> fx;
    const auto r = run_locked(fx, k_mixed, 11.0);
    std::size_t locked_frames = 0, flat_runs = 0;
    double worst_support = 0, worst_rigid = 0, worst_flat_ankle = 0, anim_slide = 0;
    for (int side = 0; side < 2; ++side) {
        const auto s = static_cast<std::size_t>(side);
        using vec3 = typename loco::scalar_traits<Scalar>::vec3;
        bool in_flat = false;
        vec3 flat_ref = vec3::Zero(), flat_toe = vec3::Zero(), flat_heel = vec3::Zero();
        int flat_len = 0;
        for (std::size_t f = 1; f < r.on.size(); ++f) {
            const auto& st = r.state[f].feet[s];
            const auto& prev = r.state[f - 1].feet[s];
            const bool locked = st.mode == loco::foot_lock_mode::locked && prev.mode == loco::foot_lock_mode::locked;
            const auto p = points(fx, r, f, side, true);
            const auto a = points(fx, r, f, side, false);
            if (st.mode == loco::foot_lock_mode::locked) {
                ++locked_frames;
                // The support point sits on its anchor (horizontally), to well under a millimetre.
                const auto& sp = st.toe_support ? p.toe : p.heel;
                worst_support = std::max(worst_support, std::hypot(static_cast<double>(sp.x() - st.anchor[0]),
                                                                   static_cast<double>(sp.y() - st.anchor[1])));
                // The foot moved rigidly: ankle, toe and heel keep their animated offsets from each other.
                worst_rigid = std::max(worst_rigid, static_cast<double>(((p.toe - p.ankle) - (a.toe - a.ankle)).norm()));
                worst_rigid = std::max(worst_rigid, static_cast<double>(((p.heel - p.ankle) - (a.heel - a.ankle)).norm()));
            }
            if (locked && prev.toe_support == st.toe_support) {
                // Without the lock, the same support point drifts (that is what the lock removes).
                const auto a0 = points(fx, r, f - 1, side, false);
                anim_slide += st.toe_support ? hdist(a.toe, a0.toe) : hdist(a.heel, a0.heel);
            }
            // Flat foot (the animated foot keeps its orientation: heel and toe stay within 0.5 mm of their offsets
            // from the ankle at the start of the run): the locked ANKLE itself holds still (horizontally).
            if (!locked) {
                in_flat = false;
                continue;
            }
            if (!in_flat) {
                in_flat = true;
                const auto a0 = points(fx, r, f - 1, side, false);
                flat_toe = a0.toe - a0.ankle;
                flat_heel = a0.heel - a0.ankle;
                flat_ref = points(fx, r, f - 1, side, true).ankle;
                flat_len = 0;
            }
            if (((a.toe - a.ankle) - flat_toe).norm() > Scalar(5e-4) || ((a.heel - a.ankle) - flat_heel).norm() > Scalar(5e-4)) {
                in_flat = false;
                continue;
            }
            if (++flat_len == 5) ++flat_runs;  // runs of at least 5 frames count
            // Horizontally: the lock holds the foot on the ground plane; its height is the animation's.
            worst_flat_ankle = std::max(worst_flat_ankle, hdist(p.ankle, flat_ref));
        }
    }
    MESSAGE("locked frames " << locked_frames << ", support point off its anchor <= " << worst_support * 1000
                             << " mm, rigid-foot error " << worst_rigid * 1000 << " mm, flat runs " << flat_runs
                             << ", ankle motion in them <= " << worst_flat_ankle * 1000 << " mm, animated drift "
                             << anim_slide * 100 << " cm");
    CHECK(locked_frames > 600);
    CHECK(flat_runs > 0);
    CHECK(worst_support < 1e-3);
    CHECK(worst_rigid < 1e-4);
    CHECK(worst_flat_ankle < 1e-3);
    CHECK(anim_slide > 0.05);  // the unlocked motion does slide: the check above is not vacuous
}

TEST_CASE_TEMPLATE("foot lock: the per-frame stance test (flat table) agrees with gait_stance", Scalar, float, double) {
    quality_fixture<Scalar> fx;
    const auto r = run_locked(fx, k_mixed, 11.0);
    std::size_t mismatches = 0, in_stance = 0;
    for (std::size_t f = 0; f < r.report.size(); ++f)
        for (std::size_t s = 0; s < 2; ++s) {
            mismatches += r.report[f].stance[s] != r.stance_ref[f][s] ? 1 : 0;
            in_stance += r.stance_ref[f][s] ? 1 : 0;
        }
    MESSAGE(r.report.size() << " frames, " << in_stance << " foot-frames in stance");
    CHECK(mismatches == 0);
    CHECK(in_stance > r.report.size() / 2);      // both outcomes occur: the comparison is not vacuous
    CHECK(in_stance < 2 * r.report.size() - 50);
}

TEST_CASE_TEMPLATE("foot lock: a standing sample blended in does not hide a step's swings", Scalar, float, double) {
    quality_fixture<Scalar> fx;
    int standing = -1, step = -1;
    for (std::size_t i = 0; i < fx.lib.sample_count(); ++i) {
        const auto& sm = fx.lib.sample(i);
        const bool steady = loco::steady_sample(sm);
        // Steady exactly when both feet stand through the whole cycle (here: the derived standing sample only).
        CHECK(steady == (sm.contacts[0].size() == 1 && sm.contacts[1].size() == 1 &&
                         sm.contacts[0][0].end - sm.contacts[0][0].start > Scalar(0.999) &&
                         sm.contacts[1][0].end - sm.contacts[1][0].start > Scalar(0.999)));
        if (steady) standing = static_cast<int>(i);
        else if (step < 0) step = static_cast<int>(i);
    }
    REQUIRE(standing >= 0);
    REQUIRE(step >= 0);
    const Scalar thr = fx.lock->options().contact_threshold;
    loco::blend_weights<Scalar> b;
    b.count = 2;
    b.samples = {{standing, step, 0, 0}};
    b.weights = {{Scalar(0.75), Scalar(0.25), 0, 0}};
    loco::blend_weights<Scalar> mostly = b;  // stepping weight below gait_weight_min: the blend stands
    mostly.weights = {{Scalar(0.97), Scalar(0.03), 0, 0}};
    std::size_t swing = 0;
    for (int k = 0; k < 200; ++k) {
        const Scalar phi = Scalar(k) / Scalar(200);
        for (int f = 0; f < 2; ++f) {
            bool own = false;  // the step's own contact at phi
            for (const auto& iv : fx.lib.sample(static_cast<std::size_t>(step)).contacts[static_cast<std::size_t>(f)]) own = own || iv.contains(phi);
            CHECK(loco::gait_stance(fx.lib, b, f, phi, thr) == own);
            CHECK(loco::blended_stance(fx.lib, b, f, phi) >= thr);  // the plain sum: stance all through
            CHECK(loco::gait_stance(fx.lib, mostly, f, phi, thr));
            swing += own ? 0 : 1;
        }
    }
    CHECK(swing > 40);
}

// The pose of blend `b` at registered phase u, the walker standing on the origin (ground pose 0): the frame row (joint
// channels; the root's are not written) and the pelvis transform, as controller::step composes them.
template <class Scalar>
void blend_pose(const loco::motion_library<Scalar>& lib, const loco::blend_weights<Scalar>& b, Scalar u, std::vector<Scalar>& row,
                loco::root_transform<Scalar>& root) {
    std::vector<Scalar> val(lib.stride(), Scalar(0)), trend(lib.stride(), Scalar(0));
    loco::evaluate_blend(lib, b, u, val.data());
    loco::accumulate_trend(lib, b, Scalar(1), trend.data());
    for (std::size_t c = 0; c < lib.channel_count(); ++c) val[c] += trend[c] * u;
    row.assign(lib.dof_count(), Scalar(0));
    const auto map = lib.joint_dof_map();
    for (std::size_t j = 0; j < map.size(); ++j) row[static_cast<std::size_t>(map[j])] = val[loco::root_residual_channels + j];
    const auto& q = lib.data().base_rotation;
    root = loco::compose_root(loco::ground_pose<Scalar>{}, val.data(), typename loco::scalar_traits<Scalar>::quat(q[0], q[1], q[2], q[3]));
}

TEST_CASE_TEMPLATE("foot lock: a step shrunk by a standing sample is lifted to its own sample's toe clearance", Scalar, float,
                   double) {
    // 75 % standing with 25 % of a step: the blend's toe rises a quarter of the step's; the lift keeps it at the
    // step's own toe clearance (times the bump), well above swing_clearance (the lift of a blend of steps alone).
    quality_fixture<Scalar> fx;
    int standing = -1, step = -1;
    for (std::size_t i = 0; i < fx.lib.sample_count(); ++i) {
        if (loco::steady_sample(fx.lib.sample(i))) standing = static_cast<int>(i);
        else if (step < 0 && fx.lib.sample(i).v > Scalar(0.9)) step = static_cast<int>(i);
    }
    REQUIRE(standing >= 0);
    REQUIRE(step >= 0);
    const auto in_stance = [&](int f, double u) {
        for (const auto& iv : fx.lib.sample(static_cast<std::size_t>(step)).contacts[static_cast<std::size_t>(f)])
            if (iv.contains(static_cast<Scalar>(u))) return true;
        return false;
    };
    // The step's own toe clearance: its toe joint above its lowest in the step's stance, highest over its swing.
    std::vector<Scalar> row;
    loco::root_transform<Scalar> root;
    loco::blend_weights<Scalar> one;
    one.count = 1;
    one.samples = {{step, 0, 0, 0}};
    one.weights = {{Scalar(1), 0, 0, 0}};
    double peak[2] = {0, 0};
    for (int f = 0; f < 2; ++f) {
        std::vector<double> z(200);
        double level = 1e9;
        for (int k = 0; k < 200; ++k) {
            blend_pose(fx.lib, one, Scalar(k) / Scalar(200), row, root);
            z[static_cast<std::size_t>(k)] = static_cast<double>(fx.lock->foot_points(f, root, loco::span<const Scalar>(row)).toe.z());
            if (in_stance(f, k / 200.0)) level = std::min(level, z[static_cast<std::size_t>(k)]);
        }
        for (int k = 0; k < 200; ++k)
            if (!in_stance(f, k / 200.0)) peak[f] = std::max(peak[f], z[static_cast<std::size_t>(k)] - level);
    }
    const double c = static_cast<double>(fx.lock->options().swing_clearance);
    const double w = 0.25, x = w / loco::detail::swing_full_weight<double>, bump_top = x * x * (3 - 2 * x);
    MESSAGE("the step's toe clearance " << peak[0] * 100 << " / " << peak[1] * 100 << " cm; swing_clearance " << c * 100 << " cm");
    REQUIRE(std::min(peak[0], peak[1]) * bump_top > c + 0.01);

    loco::blend_weights<Scalar> b;
    b.count = 2;
    b.samples = {{standing, step, 0, 0}};
    b.weights = {{Scalar(1 - w), Scalar(w), 0, 0}};
    const Scalar T = loco::blended_period(fx.lib, b), dt = Scalar(1) / Scalar(60);
    loco::foot_lock_state<Scalar> st;
    double lifted[2] = {0, 0}, animated[2] = {0, 0};
    int swings[2] = {0, 0};
    const int frames = static_cast<int>(4 * T / dt);
    for (int k = 0; k < frames; ++k) {
        const Scalar phi = static_cast<Scalar>(std::fmod(static_cast<double>(k) * static_cast<double>(dt / T), 1.0));
        const Scalar u = loco::blended_registered_phase(fx.lib, b, phi);
        blend_pose(fx.lib, b, u, row, root);
        const auto off = row;
        const auto rep = fx.lock->apply(st, b, u, dt, root, loco::span<Scalar>(row));
        REQUIRE(rep.applied);
        if (static_cast<Scalar>(k) * dt < T) continue;  // the first cycle sets the stance levels
        for (int f = 0; f < 2; ++f) {
            const auto s = static_cast<std::size_t>(f);
            if (rep.stance[s] || !st.feet[s].floor_valid) continue;
            ++swings[f];
            const double floor = static_cast<double>(st.feet[s].floor);
            lifted[f] = std::max(lifted[f], static_cast<double>(fx.lock->foot_points(f, root, loco::span<const Scalar>(row)).toe.z()) - floor);
            animated[f] = std::max(animated[f], static_cast<double>(fx.lock->foot_points(f, root, loco::span<const Scalar>(off)).toe.z()) - floor);
        }
    }
    for (int f = 0; f < 2; ++f) {
        MESSAGE("foot " << f << ": " << swings[f] << " swing frames, toe animated up to " << animated[f] * 100 << " cm, lifted to "
                        << lifted[f] * 100 << " cm (the step's clearance x the bump's top: " << peak[f] * bump_top * 100 << " cm)");
        CHECK(swings[f] > 20);
        CHECK(animated[f] < c + 0.005);
        CHECK(lifted[f] > 0.85 * peak[f] * bump_top);
        CHECK(lifted[f] < peak[f] + 0.005);
    }
}

TEST_CASE_TEMPLATE("foot lock: no joint angle jumps at lock or release", Scalar, float, double) {
    quality_fixture<Scalar> fx;
    const auto r = run_locked(fx, k_mixed, 11.0);
    const std::size_t dofs = fx.lib.dof_count();
    double max_off = 0, max_on = 0, max_event_step = 0, foot_off = 0, foot_on = 0;
    std::size_t events = 0;
    for (std::size_t f = 1; f < r.on.size(); ++f) {
        bool event = false;
        for (int s = 0; s < 2; ++s)
            event = event || r.report[f].mode[static_cast<std::size_t>(s)] != r.report[f - 1].mode[static_cast<std::size_t>(s)];
        events += event ? 1 : 0;
        double step_on = 0;
        for (std::size_t d = 6; d < dofs; ++d) {
            max_off = std::max(max_off, static_cast<double>(std::abs(r.off[f][d] - r.off[f - 1][d])));
            step_on = std::max(step_on, static_cast<double>(std::abs(r.on[f][d] - r.on[f - 1][d])));
        }
        max_on = std::max(max_on, step_on);
        if (event) max_event_step = std::max(max_event_step, step_on);
        // World displacement of each ankle in one frame: the lock never makes a foot move faster than the animation's
        // fastest foot.
        for (int side = 0; side < 2; ++side) {
            foot_off = std::max(foot_off, static_cast<double>((points(fx, r, f, side, false).ankle - points(fx, r, f - 1, side, false).ankle).norm()));
            foot_on = std::max(foot_on, static_cast<double>((points(fx, r, f, side, true).ankle - points(fx, r, f - 1, side, true).ankle).norm()));
        }
    }
    const double deg = 180 / 3.14159265358979323846;
    MESSAGE("per-frame channel change: " << max_off * deg << " deg without, " << max_on * deg << " deg with the lock ("
                                         << max_event_step * deg << " at the " << events << " lock/release frames); "
                                         << "fastest ankle " << foot_off * 1000 << " mm/frame without, " << foot_on * 1000
                                         << " with");
    CHECK(events > 20);
    CHECK(max_on <= 1.25 * max_off);
    CHECK(max_event_step <= max_off);
    CHECK(foot_on <= 1.25 * foot_off);
}

TEST_CASE_TEMPLATE("foot lock: only the leg channels change", Scalar, float, double) {
    quality_fixture<Scalar> fx;
    const auto r = run_locked(fx, k_mixed, 4.0);
    const loco::skeleton& s = fx.lib.skeleton().hierarchy;
    std::vector<char> leg(fx.lib.dof_count(), 0);
    for (const char* n : {"LeftUpLeg", "LeftLeg", "LeftFoot", "RightUpLeg", "RightLeg", "RightFoot"}) {
        const int j = s.find_joint(n);
        REQUIRE(j >= 0);
        for (int i = 0; i < s.rotation_count(j); ++i) leg[static_cast<std::size_t>(s.rotation_dof(j, i))] = 1;
    }
    std::size_t changed = 0, wrong = 0;
    for (std::size_t f = 0; f < r.on.size(); ++f)
        for (std::size_t d = 0; d < leg.size(); ++d)
            if (r.on[f][d] != r.off[f][d]) (leg[d] ? changed : wrong) += 1;
    CHECK(changed > 0);
    CHECK(wrong == 0);
}

TEST_CASE_TEMPLATE("foot lock: an unreachable target releases the lock instead of stretching the leg", Scalar, float, double) {
    loco::foot_lock_options<Scalar> fo;
    fo.max_correction = Scalar(10);  // so that reach, not the correction cap, is what releases
    quality_fixture<Scalar> fx({}, fo);
    fl_walk_to_lock<Scalar> w(fx);
    auto& [ctx, fls, ch, root, dt, side] = w;
    const auto su = static_cast<std::size_t>(side);
    // The body is pulled 0.6 m back in one frame while the foot is held: the ankle would have to leave its reach.
    auto rep = fx.ctrl->step(ctx, Scalar(0), {{Scalar(1), Scalar(0), Scalar(0)}}, loco::span<Scalar>(ch), root);
    const Scalar c = std::cos(ctx.ground().theta), sn = std::sin(ctx.ground().theta);
    root.position += typename loco::scalar_traits<Scalar>::vec3(Scalar(-0.6) * c, Scalar(-0.6) * sn, Scalar(0));
    const auto before = fx.lock->foot_points(side, root, loco::span<const Scalar>(ch));
    const auto lr = fx.lock->apply(fls, rep.blend, rep.phase, Scalar(0), root, loco::span<Scalar>(ch));
    CHECK(lr.released[su] == loco::foot_lock_release::reach);
    CHECK(fls.feet[su].mode == loco::foot_lock_mode::releasing);
    CHECK(fls.feet[su].blocked);
    const auto after = fx.lock->foot_points(side, root, loco::span<const Scalar>(ch));
    const Scalar l1 = (before.knee - before.hip).norm(), l2 = (before.ankle - before.knee).norm();
    // Bone lengths kept, and the leg never straighter than the reach limit.
    CHECK(static_cast<double>((after.knee - after.hip).norm()) == doctest::Approx(static_cast<double>(l1)).epsilon(1e-4));
    CHECK(static_cast<double>((after.ankle - after.knee).norm()) == doctest::Approx(static_cast<double>(l2)).epsilon(1e-4));
    CHECK(static_cast<double>((after.ankle - after.hip).norm()) <= static_cast<double>(fo.max_reach * (l1 + l2)) * (1 + 1e-5));
    // Not re-locked while the stance lasts; the correction fades to zero.
    bool relocked_in_stance = false;
    for (int f = 0; f < 120; ++f) {
        rep = fx.ctrl->step(ctx, dt, {{Scalar(1), Scalar(0), Scalar(0)}}, loco::span<Scalar>(ch), root);
        root.position += typename loco::scalar_traits<Scalar>::vec3(Scalar(-0.6) * c, Scalar(-0.6) * sn, Scalar(0));
        const auto x = fx.lock->apply(fls, rep.blend, rep.phase, dt, root, loco::span<Scalar>(ch));
        if (!x.stance[su]) break;
        relocked_in_stance = relocked_in_stance || fls.feet[su].mode == loco::foot_lock_mode::locked;
        const auto p = fx.lock->foot_points(side, root, loco::span<const Scalar>(ch));
        CHECK(static_cast<double>((p.ankle - p.hip).norm()) <= static_cast<double>(fo.max_reach * (l1 + l2)) * (1 + 1e-4));
    }
    CHECK_FALSE(relocked_in_stance);
}

TEST_CASE_TEMPLATE("foot lock: an anchor slightly out of reach raises the foot over it instead of releasing", Scalar, float,
                   double) {
    using vec3 = typename loco::scalar_traits<Scalar>::vec3;
    loco::foot_lock_options<Scalar> fo;
    fo.max_correction = Scalar(10);  // so that only reach and max_raise decide
    fo.raise_reach = Scalar(1);
    quality_fixture<Scalar> fx({}, fo);
    fl_walk_to_lock<Scalar> w(fx);
    auto& [ctx, fls, ch, root, dt, side] = w;
    (void)dt;
    const auto su = static_cast<std::size_t>(side);
    const auto rep = fx.ctrl->step(ctx, Scalar(0), {{Scalar(1), Scalar(0), Scalar(0)}}, loco::span<Scalar>(ch), root);
    const Scalar c = std::cos(ctx.ground().theta), sn = std::sin(ctx.ground().theta);
    const auto animated = fx.lock->foot_points(side, root, loco::span<const Scalar>(ch));
    const Scalar l1 = (animated.knee - animated.hip).norm(), l2 = (animated.ankle - animated.knee).norm();
    const double reach = static_cast<double>(fo.max_reach * (l1 + l2));
    // The body pulled back by the first whole centimetre that puts the held ankle out of reach (computed here from
    // the anchor and the animated points), plus one.
    const loco::foot_lock_foot<Scalar> held = fls.feet[su];
    double pull = -1, need = 0;
    for (int cm = 1; cm < 60 && pull < 0; ++cm) {
        loco::root_transform<Scalar> moved = root;
        moved.position += vec3(Scalar(-0.01 * cm) * c, Scalar(-0.01 * cm) * sn, Scalar(0));
        const auto p = fx.lock->foot_points(side, moved, loco::span<const Scalar>(ch));
        const vec3& sp = held.toe_support ? p.toe : p.heel;
        const double tx = static_cast<double>(p.ankle.x() + (held.anchor[0] - sp.x()) - p.hip.x());
        const double ty = static_cast<double>(p.ankle.y() + (held.anchor[1] - sp.y()) - p.hip.y());
        const double tz = static_cast<double>(p.ankle.z() - p.hip.z());
        if (tx * tx + ty * ty + tz * tz > reach * reach) {
            pull = 0.01 * (cm + 1);
            const double hx = tx + 0.01 * static_cast<double>(c), hy = ty + 0.01 * static_cast<double>(sn);
            need = -std::sqrt(reach * reach - (hx * hx + hy * hy)) - tz;  // the rise the next centimetre needs
        }
    }
    REQUIRE(pull > 0);
    REQUIRE(need > 0);
    REQUIRE(need <= static_cast<double>(fo.max_raise));
    root.position += vec3(static_cast<Scalar>(-pull) * c, static_cast<Scalar>(-pull) * sn, Scalar(0));
    const std::vector<Scalar> unlocked = ch;
    const auto before = fx.lock->foot_points(side, root, loco::span<const Scalar>(ch));
    const auto lr = fx.lock->apply(fls, rep.blend, rep.phase, Scalar(0), root, loco::span<Scalar>(ch));
    const auto after = fx.lock->foot_points(side, root, loco::span<const Scalar>(ch));
    MESSAGE("pulled " << pull * 100 << " cm: the ankle rose " << static_cast<double>(after.ankle.z() - before.ankle.z()) * 1000
                      << " mm (computed here " << need * 1000 << " mm)");
    CHECK(lr.released[su] == loco::foot_lock_release::none);
    CHECK(fls.feet[su].mode == loco::foot_lock_mode::locked);
    // The support point still on its anchor horizontally, the ankle on the reach sphere, risen by what it needs.
    const auto& sp = fls.feet[su].toe_support ? after.toe : after.heel;
    CHECK(std::hypot(static_cast<double>(sp.x() - held.anchor[0]), static_cast<double>(sp.y() - held.anchor[1])) < 1e-4);
    CHECK(static_cast<double>((after.ankle - after.hip).norm()) <= reach * (1 + 1e-5));
    CHECK(static_cast<double>((after.ankle - after.hip).norm()) >= reach * (1 - 1e-4));
    CHECK(static_cast<double>(after.ankle.z() - before.ankle.z()) == doctest::Approx(need).epsilon(0.05));
    CHECK(static_cast<double>(lr.lift[su]) == doctest::Approx(static_cast<double>(after.ankle.z() - before.ankle.z())).epsilon(1e-3));
    // The foot keeps its animated world orientation (it is lifted, not tipped).
    CHECK(static_cast<double>(((after.toe - after.ankle) - (before.toe - before.ankle)).norm()) < 1e-5);
    // The same frame from the same state with raise_reach 0 (no horizontal distance allowed): released.
    loco::foot_lock_options<Scalar> no_raise = fo;
    no_raise.raise_reach = Scalar(0);
    auto strict = loco::foot_lock<Scalar>::create(fx.lib, no_raise);
    REQUIRE(strict.ok());
    loco::foot_lock_state<Scalar> st2;
    st2.feet[su] = held;
    st2.feet[1 - su] = fls.feet[1 - su];
    st2.started = true;
    std::vector<Scalar> ch2 = unlocked;
    const auto lr2 = strict->apply(st2, rep.blend, rep.phase, Scalar(0), root, loco::span<Scalar>(ch2));
    CHECK(lr2.released[su] == loco::foot_lock_release::reach);
}

// The swing lift's two parts, from the frames alone: the speed part w (c - h) (w from the shown toe's speed) and the
// progress part c b - h, b = smoothstep(done / r) smoothstep(left / r) with done and left bracketed by the phases of
// the frames around the swing's ends (the stance flags of the report; a boundary lies between two frames).
TEST_CASE_TEMPLATE("foot lock: the swing lift holds a low toe by its speed and by the swing's progress", Scalar, float,
                   double) {
    loco::foot_lock_options<Scalar> fo;
    fo.swing_clearance = Scalar(0.09);  // above the synthetic walker's toe through part of every swing
    quality_fixture<Scalar> fx({}, fo);
    const auto r = run_locked(fx, k_mixed, 11.0);
    const double c = static_cast<double>(fo.swing_clearance), v0 = static_cast<double>(fo.swing_speed), dt = 1.0 / 60;
    std::size_t fast_low = 0, slow_free = 0, partial = 0, bumped = 0, with_standing = 0;
    double worst_fast = 0, worst_slow = 0, worst_partial = 0, worst_floor = 0, worst_plan = 0, highest = 0;
    const double ramp = loco::detail::swing_ramp<double>;
    const auto ss = [](double x) { x = std::min(1.0, std::max(0.0, x)); return x * x * (3 - 2 * x); };
    const auto cycles = [](double x) { return x < 0 ? x + 1 : x; };
    for (int side = 0; side < 2; ++side) {
        const auto s = static_cast<std::size_t>(side);
        double floor = 0;
        bool have_floor = false, in_lock = false;
        for (std::size_t f = 0; f < r.on.size(); ++f) {
            const auto a = points(fx, r, f, side, false);
            const auto& st = r.state[f].feet[s];
            if (r.report[f].mode[s] == loco::foot_lock_mode::locked) {
                // The stance level: the lowest toe joint of the locked stance frames (computed here from the pose;
                // a new stance starts a new level).
                if (r.report[f].stance[s]) {
                    const double z = static_cast<double>(a.toe.z());
                    floor = in_lock && f > 0 && r.report[f - 1].stance[s] ? std::min(floor, z) : z;
                    in_lock = have_floor = true;
                    worst_floor = std::max(worst_floor, std::abs(static_cast<double>(st.floor) - floor));
                }
                continue;
            }
            in_lock = false;
            // A free swinging foot after a free swinging frame (its toe as shown is then the animated one).
            if (!have_floor || f == 0 || r.report[f].stance[s] || r.report[f].mode[s] != loco::foot_lock_mode::free ||
                r.report[f - 1].stance[s] || r.report[f - 1].mode[s] != loco::foot_lock_mode::free)
                continue;
            // A blend of steps alone: the progress part's height is swing_clearance (with a standing sample in the
            // blend it is the steps' own clearance: "a step shrunk by a standing sample ...").
            if (r.steady_weight[f] > 0) {
                ++with_standing;
                continue;
            }
            const auto p = points(fx, r, f, side, true), p0 = points(fx, r, f - 1, side, true);
            // A free swinging foot: the lift is vertical only, and follows the shown toe's speed.
            worst_plan = std::max(worst_plan, hdist(p.toe, a.toe));
            const double v = hdist(p.toe, p0.toe) / dt;
            const double h = static_cast<double>(a.toe.z()) - floor, lifted = static_cast<double>(p.toe.z()) - floor;
            highest = std::max(highest, lifted - h);
            // The swing around frame f: its stance ended between fs - 1 and fs, the next starts between fe - 1 and fe.
            std::size_t fs = f, fe = f;
            while (fs > 0 && !r.report[fs - 1].stance[s]) --fs;
            while (fe < r.on.size() && !r.report[fe].stance[s]) ++fe;
            if (fs == 0 || fe == r.on.size()) continue;
            const double done_lo = cycles(r.phase[f] - r.phase[fs]), done_hi = cycles(r.phase[f] - r.phase[fs - 1]);
            const double left_lo = cycles(r.phase[fe - 1] - r.phase[f]), left_hi = cycles(r.phase[fe] - r.phase[f]);
            const double b_lo = ss(done_lo / ramp) * ss(left_lo / ramp), b_hi = ss(done_hi / ramp) * ss(left_hi / ramp);
            const double x = (v - v0) / v0, by_speed = h < c ? h + ss(x) * (c - h) : h;
            const double lo = std::min(h + c, std::max(by_speed, c * b_lo)), hi = std::max(by_speed, c * b_hi);
            if (h >= c) {
                ++slow_free;
                worst_slow = std::max(worst_slow, std::abs(lifted - h));  // a toe at the clearance is left alone
            } else if (c * b_hi <= by_speed) {
                (v >= 2 * v0 ? fast_low : partial) += 1;  // the speed part decides
                worst_partial = std::max(worst_partial, std::abs(lifted - by_speed));
            } else {
                ++bumped;
                worst_fast = std::max(worst_fast, std::max(lo - lifted, lifted - hi));
            }
        }
    }
    MESSAGE(fast_low << " fast and " << partial << " slower low frames lifted by the speed part (off by " << worst_partial * 1000
                     << " mm), " << bumped << " by the progress part (outside its bracket by " << worst_fast * 1000 << " mm), "
                     << slow_free << " frames above the clearance (moved up " << worst_slow * 1000 << " mm); stance level off by "
                     << worst_floor * 1000 << " mm; horizontal toe change " << worst_plan * 1000 << " mm; largest lift "
                     << highest * 100 << " cm; " << with_standing << " frames of blends with a standing sample not checked");
    CHECK(fast_low + partial > 20);
    CHECK(bumped > 10);
    CHECK(slow_free > 10);
    CHECK(worst_fast < 1e-4);
    CHECK(worst_partial < 1e-4);
    CHECK(worst_slow < 1e-5);
    CHECK(worst_floor < 1e-6);
    CHECK(worst_plan < 1e-5);
    CHECK(highest <= c + 1e-6);
}

TEST_CASE_TEMPLATE("foot lock: with swing_clearance 0 a swinging leg stays as animated", Scalar, float, double) {
    loco::foot_lock_options<Scalar> fo;
    fo.swing_clearance = Scalar(0);
    quality_fixture<Scalar> fx({}, fo);
    const auto r = run_locked(fx, k_mixed, 6.0);
    std::size_t free_frames = 0, changed = 0;
    for (std::size_t f = 0; f < r.on.size(); ++f)
        for (std::size_t s = 0; s < 2; ++s) {
            if (r.report[f].mode[s] != loco::foot_lock_mode::free) continue;
            CHECK(r.report[f].lift[s] == Scalar(0));
            ++free_frames;
            const auto a = points(fx, r, f, static_cast<int>(s), false), p = points(fx, r, f, static_cast<int>(s), true);
            changed += (a.ankle - p.ankle).norm() > Scalar(0) ? 1 : 0;
        }
    CHECK(free_frames > 100);
    CHECK(changed == 0);
}

TEST_CASE_TEMPLATE("foot lock: bad input writes nothing; create() names what is missing", Scalar, float, double) {
    quality_fixture<Scalar> fx;
    loco::foot_lock_state<Scalar> fls;
    std::vector<Scalar> ch(fx.lib.dof_count(), Scalar(0.1));
    const std::vector<Scalar> copy = ch;
    loco::root_transform<Scalar> root;
    loco::blend_weights<Scalar> b;
    b.count = 1;
    b.weights[0] = 1;
    const auto rep = fx.lock->apply(fls, b, std::numeric_limits<Scalar>::quiet_NaN(), Scalar(0.01), root, loco::span<Scalar>(ch));
    CHECK_FALSE(rep.applied);
    CHECK(ch == copy);
    const auto rep2 = fx.lock->apply(fls, b, Scalar(0.5), Scalar(0.01), root, loco::span<Scalar>(ch.data(), ch.size() - 1));
    CHECK_FALSE(rep2.applied);
    // The in-place form resets every field of the report it is given, also when it does nothing.
    loco::foot_lock_report<Scalar> stale;
    stale.mode = {{loco::foot_lock_mode::locked, loco::foot_lock_mode::releasing}};
    stale.stance = {{true, true}};
    stale.correction = {{Scalar(0.25), Scalar(0.5)}};
    stale.released = {{loco::foot_lock_release::reach, loco::foot_lock_release::max_correction}};
    stale.applied = stale.paired = true;
    fx.lock->apply(stale, fls, b, std::numeric_limits<Scalar>::quiet_NaN(), Scalar(0.01), root, loco::span<Scalar>(ch));
    CHECK_FALSE(stale.applied);
    CHECK_FALSE(stale.paired);
    for (std::size_t si = 0; si < 2; ++si) {
        CHECK(stale.mode[si] == loco::foot_lock_mode::free);
        CHECK_FALSE(stale.stance[si]);
        CHECK(stale.correction[si] == Scalar(0));
        CHECK(stale.released[si] == loco::foot_lock_release::none);
    }
    CHECK(ch == copy);
    // A library without a hierarchy cannot be locked.
    auto d = fx.lib.data();
    d.skeleton.hierarchy = loco::skeleton();
    auto bare = loco::motion_library<Scalar>::create(d);
    REQUIRE(bare.ok());
    auto fl = loco::foot_lock<Scalar>::create(*bare);
    REQUIRE_FALSE(fl.ok());
    CHECK(fl.err().message.find("hierarchy") != std::string::npos);
    loco::semantic_map m = loco::auto_semantic_map(fx.lib.skeleton().hierarchy);
    m.set(loco::semantic_role::right_knee, -1);
    auto fl2 = loco::foot_lock<Scalar>::create(fx.lib, {}, &m);
    REQUIRE_FALSE(fl2.ok());
    CHECK(fl2.err().message.find("right_knee") != std::string::npos);
}

// The fast path's parts (runtime/detail/), where lane vectors exist.
#if defined(LOCO_LANE_VECTORS)
TEST_CASE_TEMPLATE("foot lock: the batched polynomial sin, cos and atan2 match the C library to a few ulp", Scalar, float, double) {
    using T = loco::scalar_traits<Scalar>;
    namespace d = loco::detail;
    std::mt19937_64 rng(loco_test::logged_seed(20261214, "fast trig"));
    constexpr std::size_t n = 64 * d::trig_lanes;
    std::vector<Scalar> x(n), s(n), c(n), y(n), a(n);
    // Random angles over the whole fast range, small angles, and the quadrant boundaries k pi/4 (+- 1 ulp).
    std::uniform_real_distribution<double> wide(-d::fast_trig_limit, d::fast_trig_limit), narrow(-4, 4);
    for (std::size_t i = 0; i < n; ++i) x[i] = static_cast<Scalar>(i % 3 == 0 ? wide(rng) : narrow(rng));
    for (int k = -16; k <= 16; ++k) {
        const auto b = static_cast<std::size_t>(3 * (k + 16));
        const Scalar q = static_cast<Scalar>(k * 0.78539816339744830962);
        x[b] = q;
        x[b + 1] = std::nextafter(q, Scalar(10));
        x[b + 2] = std::nextafter(q, Scalar(-10));
    }
    x[200] = Scalar(0);
    x[201] = -Scalar(0);
    x[202] = Scalar(1e-30);
    // fast_sincos against the C library (evaluated in double).
    d::fast_sincos<Scalar>(x.data(), s.data(), c.data(), n);
    double worst_s = 0, worst_c = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const double xd = static_cast<double>(x[i]);
        worst_s = std::max(worst_s, std::abs(static_cast<double>(s[i]) - std::sin(xd)));
        worst_c = std::max(worst_c, std::abs(static_cast<double>(c[i]) - std::cos(xd)));
    }
    const double eps = static_cast<double>(T::epsilon());
    MESSAGE("sin error " << worst_s / eps << " eps, cos error " << worst_c / eps << " eps");
    CHECK(worst_s <= 2 * eps);
    CHECK(worst_c <= 2 * eps);
    CHECK(s[200] == Scalar(0));
    CHECK(c[200] == Scalar(1));
    CHECK(s[202] == Scalar(1e-30));
    // Out of the fast range (and non-finite): the C library, lane block by lane block.
    std::vector<Scalar> big(d::trig_lanes, Scalar(0.5)), bs(d::trig_lanes), bc(d::trig_lanes);
    big[3] = Scalar(1e6);
    big[4] = std::numeric_limits<Scalar>::quiet_NaN();
    d::fast_sincos<Scalar>(big.data(), bs.data(), bc.data(), d::trig_lanes);
    CHECK(bs[3] == std::sin(Scalar(1e6)));
    CHECK(bc[3] == std::cos(Scalar(1e6)));
    CHECK(std::isnan(bs[4]));
    CHECK(bs[0] == std::sin(Scalar(0.5)));

    // atan2: random directions of random lengths (all octants), the axes, the diagonals, zero.
    std::uniform_real_distribution<double> ang(-T::pi, T::pi), len(-3, 3);
    for (std::size_t i = 0; i < n; ++i) {
        const double t = ang(rng), r = std::pow(10.0, len(rng));
        y[i] = static_cast<Scalar>(r * std::sin(t));
        x[i] = static_cast<Scalar>(r * std::cos(t));
    }
    const Scalar special[][2] = {{0, 1}, {1, 0}, {0, -1}, {-1, 0}, {1, 1}, {-1, 1}, {1, -1}, {-1, -1}, {0, 0}, {Scalar(1e-30), 1}};
    for (std::size_t i = 0; i < 10; ++i) {
        y[i] = special[i][0];
        x[i] = special[i][1];
    }
    // fast_atan2 against the C library.
    d::fast_atan2<Scalar>(y.data(), x.data(), a.data(), n);
    double worst_a = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const double ref = std::atan2(static_cast<double>(y[i]), static_cast<double>(x[i]));
        worst_a = std::max(worst_a, std::abs(static_cast<double>(a[i]) - ref));
    }
    MESSAGE("atan2 error " << worst_a / eps << " eps (angles up to pi)");
    CHECK(worst_a <= 4 * eps);
    CHECK(a[0] == Scalar(0));
    CHECK(a[8] == Scalar(0));
}

TEST_CASE_TEMPLATE("foot lock: the small-argument atan2 of the Euler deltas gives lane_atan2's bits", Scalar, float, double) {
    // lane_atan2_small (taken when every lane of a block has x > 0 and |y| <= tan(pi/8) x) must return what
    // lane_atan2 returns there, bit for bit (euler_nearest_block chooses between them per block): random
    // arguments inside that cone, at its edge, signed zeros, tiny and subnormal y, and y below atan_tiny.
    namespace d = loco::detail;
    using V = typename d::lane_block<Scalar>::type;
    constexpr std::size_t W = d::lane_block<Scalar>::width;
    std::mt19937_64 rng(loco_test::logged_seed(2312, "small atan2"));
    std::uniform_real_distribution<double> frac(-1, 1), len(-3, 3);
    const Scalar t8 = d::atan2_tan_pi_8<Scalar>;
    const Scalar tiny = std::numeric_limits<Scalar>::denorm_min();
    std::size_t checked = 0, mismatches = 0;
    for (int trial = 0; trial < 4000; ++trial) {
        V y{}, x{}, general, small;
        for (std::size_t l = 0; l < W; ++l) {
            const Scalar xv = static_cast<Scalar>(std::pow(10.0, len(rng)));
            Scalar yv = static_cast<Scalar>(frac(rng)) * t8 * xv;
            switch ((trial + static_cast<int>(l)) % 8) {
                case 0: yv = Scalar(0); break;
                case 1: yv = -Scalar(0); break;
                case 2: yv = (l % 2 ? -tiny : tiny); break;  // subnormal
                case 3: yv = static_cast<Scalar>(frac(rng) * 1e-7) * xv; break;  // z below atan_tiny (float)
                case 4: yv = (l % 2 ? -t8 : t8) * xv; break;  // the cone's edge
                default: break;
            }
            if (!(std::abs(yv) <= t8 * xv)) yv = Scalar(0);
            y[l] = yv;
            x[l] = xv;
        }
        d::lane_atan2<Scalar>(y, x, general);
        d::lane_atan2_small<Scalar>(y, x, small);
        for (std::size_t l = 0; l < W; ++l) {
            ++checked;
            const Scalar g = general[l], sm = small[l];
            mismatches += std::memcmp(&g, &sm, sizeof(Scalar)) != 0 ? 1 : 0;
        }
    }
    MESSAGE(checked << " arguments, " << mismatches << " bit mismatches");
    CHECK(mismatches == 0);
}

TEST_CASE_TEMPLATE("foot lock: the trig-free two-bone IK rotations agree with skeleton/kinematics' two_bone_ik", Scalar, float, double) {
    using vec3 = typename loco::scalar_traits<Scalar>::vec3;
    std::mt19937_64 rng(loco_test::logged_seed(7, "two-bone chains"));
    std::uniform_real_distribution<double> u(-1, 1);
    auto rnd = [&](double scale) {
        return vec3(static_cast<Scalar>(scale * u(rng)), static_cast<Scalar>(scale * u(rng)), static_cast<Scalar>(scale * u(rng)));
    };
    double worst_rot = 0, worst_end = 0;
    int reached = 0;
    for (int trial = 0; trial < 500; ++trial) {
        const vec3 a = rnd(1), b = a + rnd(0.5), c = b + rnd(0.5);
        const vec3 target = a + rnd(0.6), pole = rnd(1);
        const auto ref = loco::two_bone_ik<Scalar>(a, b, c, target, pole);
        const auto fast = loco::detail::two_bone_ik_rotations<Scalar>(a, b, c, target, pole);
        // Out of reach the chain is stretched (or folded) straight, where the knee's height h = sqrt(l1^2 - x^2) is
        // sqrt(round-off): the deltas are then compared through the end point only.
        if (ref.reached) {
            worst_rot = std::max(worst_rot, static_cast<double>((fast.root_delta - ref.root_delta.toRotationMatrix()).cwiseAbs().maxCoeff()));
            worst_rot = std::max(worst_rot, static_cast<double>((fast.mid_delta - ref.mid_delta.toRotationMatrix()).cwiseAbs().maxCoeff()));
        }
        // The chain rebuilt from the deltas ends where two_bone_ik says (and on the target when reachable).
        const vec3 nb = a + fast.root_delta * (b - a);
        const vec3 nc = nb + fast.mid_delta * (fast.root_delta * (c - b));
        worst_end = std::max(worst_end, static_cast<double>((nc - ref.end).norm()));
        if (ref.reached) {
            ++reached;
            worst_end = std::max(worst_end, static_cast<double>((nc - target).norm()));
        }
    }
    const double tol = std::is_same<Scalar, float>::value ? 3e-4 : 1e-11;  // float: targets near full stretch
    MESSAGE("max rotation entry difference " << worst_rot << ", end point " << worst_end << " m (" << reached << " reached)");
    CHECK(reached > 100);
    CHECK(worst_rot < tol);
    CHECK(worst_end < tol);
}

TEST_CASE_TEMPLATE("foot lock: the lane-batched Euler angles (euler_args + euler_nearest_batch) agree with euler_nearest",
                   Scalar, float, double) {
    using mat3 = typename loco::scalar_traits<Scalar>::mat3;
    using T = loco::scalar_traits<Scalar>;
    namespace d = loco::detail;
    constexpr std::size_t L = d::euler_slot;
    std::mt19937_64 rng(loco_test::logged_seed(1214, "euler batch"));
    std::uniform_real_distribution<double> ang(-3.14159, 3.14159), mid(-1.52, 1.52), noise(-0.3, 0.3);
    std::uniform_int_distribution<int> turns(-2, 2), coin(0, 3);
    const int orders[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    auto rotation = [](const int* ax, const Scalar* e) {
        mat3 r = mat3::Identity();
        for (int q = 0; q < 3; ++q) loco::detail::post_rotate_axis(r, ax[q], e[q]);
        return r;
    };
    double worst_ref = 0, worst_rot = 0;
    int alternatives = 0, gimbal = 0, compared = 0;
    for (int trial = 0; trial < 400; ++trial) {
        Scalar y[3 * L], x[3 * L], n[3 * L], sn[3 * L], cn[3 * L], out[3 * L], refs[3 * L];
        mat3 r[L];
        int code[L];
        bool comparable[L];
        for (std::size_t l = 0; l < L; ++l) {
            const int* ax = orders[(trial + static_cast<int>(l)) % 6];
            code[l] = 9 * ax[0] + 3 * ax[1] + ax[2];
            // r = A^T B with B = A R(e): A a random rotation, e random; some at (or next to) gimbal lock.
            const int kind = coin(rng);
            Scalar e[3] = {static_cast<Scalar>(ang(rng)), static_cast<Scalar>(mid(rng)), static_cast<Scalar>(ang(rng))};
            if (kind == 0 && l == 7) e[1] = static_cast<Scalar>((trial % 2 ? 1 : -1) * T::half_pi);
            const Scalar ea[3] = {static_cast<Scalar>(ang(rng)), static_cast<Scalar>(ang(rng)), static_cast<Scalar>(ang(rng))};
            const int xyz[3] = {0, 1, 2};
            const mat3 A = rotation(xyz, ea);
            const mat3 B = A * rotation(ax, e);
            r[l] = A.transpose() * B;
            d::euler_args<Scalar>(code[l], A, B, y, x, l);
            // Animated angles near the principal solution or near the alternative, a few turns away.
            const bool near_alt = kind == 1;
            const Scalar base[3] = {near_alt ? e[0] + T::pi : e[0], near_alt ? T::pi - e[1] : e[1],
                                    near_alt ? e[2] + T::pi : e[2]};
            std::array<Scalar, 3> nv{};
            for (std::size_t q = 0; q < 3; ++q) {
                nv[q] = static_cast<Scalar>(static_cast<double>(base[q]) + 2 * 3.14159265358979323846 * turns(rng) + noise(rng));
                n[q * L + l] = nv[q];
                sn[q * L + l] = std::sin(nv[q]);
                cn[q * L + l] = std::cos(nv[q]);
            }
            // The reference (C library asin/atan2) where the choice is not a near tie and not at gimbal lock.
            const char order[4] = {static_cast<char>('X' + ax[0]), static_cast<char>('X' + ax[1]), static_cast<char>('X' + ax[2]), 0};
            const auto ref = d::euler_nearest<Scalar>(order, r[l], nv);
            comparable[l] = std::abs(std::abs(static_cast<double>(e[1])) - T::half_pi) > 0.05;
            if (comparable[l]) {
                const auto p = loco::to_euler_ordered<Scalar>(order, r[l]);
                double dp = 0, da = 0;  // distances of the two solutions (reference rule)
                const Scalar alt[3] = {p[0] + T::pi, T::pi - p[1], p[2] + T::pi};
                for (std::size_t q = 0; q < 3; ++q) {
                    dp += std::abs(static_cast<double>(loco::align_branch(p[q], nv[q]) - nv[q]));
                    da += std::abs(static_cast<double>(loco::align_branch(alt[q], nv[q]) - nv[q]));
                }
                comparable[l] = std::abs(dp - da) > 1e-3;
                if (comparable[l]) alternatives += da < dp ? 1 : 0;
            }
            for (std::size_t q = 0; q < 3; ++q) refs[q * L + l] = ref[q];
        }
        d::euler_nearest_batch<Scalar>(y, x, n, sn, cn, out);
        for (std::size_t l = 0; l < L; ++l) {
            const int ax[3] = {code[l] / 9, (code[l] / 3) % 3, code[l] % 3};
            const Scalar e[3] = {out[l], out[L + l], out[2 * L + l]};
            worst_rot = std::max(worst_rot, static_cast<double>((rotation(ax, e) - r[l]).cwiseAbs().maxCoeff()));
            if (std::abs(std::abs(std::remainder(static_cast<double>(e[1]), T::two_pi)) - T::half_pi) < 1e-3) ++gimbal;
            if (!comparable[l]) continue;
            ++compared;
            for (std::size_t q = 0; q < 3; ++q)
                worst_ref = std::max(worst_ref, std::abs(static_cast<double>(out[q * L + l] - refs[q * L + l])) /
                                                    (1 + std::abs(static_cast<double>(refs[q * L + l]))));
        }
    }
    const double eps = static_cast<double>(T::epsilon());
    MESSAGE("vs euler_nearest: " << worst_ref / eps << " eps (relative), rebuilt rotation " << worst_rot / eps << " eps; "
                                 << compared << " compared, " << alternatives << " alternatives, " << gimbal << " at gimbal lock");
    CHECK(compared > 2000);
    CHECK(alternatives > 400);
    CHECK(gimbal > 20);
    CHECK(worst_ref < 64 * eps);
    CHECK(worst_rot < 64 * eps);
}
#endif


TEST_CASE_TEMPLATE("foot lock: both legs side by side (the paired path) give the per-leg result", Scalar, float, double) {
    quality_fixture<Scalar> fx;
#if defined(LOCO_LANE_VECTORS)
    REQUIRE(loco::detail::foot_lock_access::paired(*fx.lock));  // the synthetic library's legs have the same chain
#else
    REQUIRE_FALSE(loco::detail::foot_lock_access::paired(*fx.lock));
#endif
    loco::controller_context<Scalar> ctx;
    REQUIRE(fx.ctrl->resize(ctx));
    loco::foot_lock_state<Scalar> ref;  // the per-leg path's state, which every frame starts from
    std::vector<Scalar> ch(fx.lib.dof_count(), Scalar(0)), a, b, c, e;
    loco::root_transform<Scalar> root;
    loco::foot_lock_report<Scalar> last;  // the previous frame's report: what the in-place form is handed
    last.applied = last.paired = true;
    const Scalar dt = Scalar(1) / Scalar(60);
    const double tol = std::is_same<Scalar, float>::value ? 2e-5 : 1e-12;  // rad; where multiply-adds are contracted
    std::size_t both_solved = 0, paired_frames = 0, identical = 0, compared = 0;
    double worst = 0, worst_anchor = 0;
    for (std::size_t f = 0; f < 660; ++f) {
        const double t = static_cast<double>(f) / 60;
        segment cmd = k_mixed.front();
        for (const auto& sg : k_mixed)
            if (sg.t <= t) cmd = sg;
        const auto rep = fx.ctrl->step(ctx, dt, {{Scalar(cmd.v), Scalar(cmd.omega), Scalar(cmd.v_lateral)}},
                                       loco::span<Scalar>(ch), root);
        a = b = c = e = ch;
        loco::foot_lock_state<Scalar> sa = ref, sc = ref, se = ref;
        const auto ra = fx.lock->apply(sa, rep.blend, rep.phase, dt, root, loco::span<Scalar>(a));
        // The in-place form (controller::step's) gives the same report, state and pose, from a report left over.
        loco::foot_lock_report<Scalar> re = last;
        fx.lock->apply(re, se, rep.blend, rep.phase, dt, root, loco::span<Scalar>(e));
        CHECK(e == a);
        CHECK(se.started == sa.started);
        for (std::size_t si = 0; si < 2; ++si) {
            const auto &x = se.feet[si], &y = sa.feet[si];
            CHECK(x.mode == y.mode);
            CHECK(x.stance == y.stance);
            CHECK(x.blocked == y.blocked);
            CHECK(x.toe_support == y.toe_support);
            CHECK(x.last_release == y.last_release);
            for (std::size_t k = 0; k < 3; ++k) CHECK(x.anchor[k] == y.anchor[k]);
            for (std::size_t k = 0; k < 2; ++k) {
                CHECK(x.offset[k] == y.offset[k]);
                CHECK(x.applied[k] == y.applied[k]);
            }
            CHECK(x.fade == y.fade);
            CHECK(x.release_elapsed == y.release_elapsed);
        }
        CHECK(re.applied);
        CHECK(re.paired == ra.paired);
        for (std::size_t si = 0; si < 2; ++si) {
            CHECK(re.mode[si] == ra.mode[si]);
            CHECK(re.stance[si] == ra.stance[si]);
            CHECK(re.correction[si] == ra.correction[si]);
            CHECK(re.released[si] == ra.released[si]);
        }
        last = ra;
        const auto rb = loco::detail::foot_lock_access::apply_path<loco::detail::foot_lock_path::per_leg>(*fx.lock, ref, rep.blend, rep.phase, dt, root, loco::span<Scalar>(b));
        const auto rc = loco::detail::foot_lock_access::apply_path<loco::detail::foot_lock_path::paired_fallback>(*fx.lock, sc, rep.blend, rep.phase, dt, root,
                                            loco::span<Scalar>(c));
        both_solved += (rb.mode[0] != loco::foot_lock_mode::free && rb.mode[1] != loco::foot_lock_mode::free) ? 1 : 0;
        paired_frames += ra.paired ? 1 : 0;
        CHECK_FALSE(rb.paired);  // the per-leg path and the fallback never solve side by side
        CHECK_FALSE(rc.paired);
        for (std::size_t i = 0; i < ch.size(); ++i) {
            for (const Scalar x : {a[i], c[i]}) {
                worst = std::max(worst, std::abs(static_cast<double>(x) - static_cast<double>(b[i])));
                identical += x == b[i] ? 1 : 0;
                ++compared;
            }
        }
        for (std::size_t si = 0; si < 2; ++si) {
            CHECK(ra.mode[si] == rb.mode[si]);
            CHECK(rc.mode[si] == rb.mode[si]);
            CHECK(ra.released[si] == rb.released[si]);
            CHECK(ra.stance[si] == rb.stance[si]);
            CHECK(sa.feet[si].toe_support == ref.feet[si].toe_support);
            for (std::size_t k = 0; k < 3; ++k)
                for (const auto* s2 : {&sa, &sc})
                    worst_anchor = std::max(worst_anchor, std::abs(static_cast<double>(s2->feet[si].anchor[k]) -
                                                                   static_cast<double>(ref.feet[si].anchor[k])));
        }
    }
    MESSAGE(both_solved << " frames with both legs locked or fading, " << paired_frames << " solved side by side; " << identical << " of " << compared
                        << " channel values identical to the per-leg path, worst difference " << worst << " rad, anchors "
                        << worst_anchor << " m");
    CHECK(both_solved > 200);
#if defined(LOCO_LANE_VECTORS)
    // Every frame that ends with both legs solving was solved side by side (this walk meets no degenerate case), so
    // the comparison above is of the paired IK and not of its fallback.
    CHECK(paired_frames >= both_solved);
#else
    CHECK(paired_frames == 0);
#endif
    CHECK(worst <= tol);
    CHECK(worst_anchor <= tol);
#if !defined(__FMA__)
    CHECK(identical == compared);  // no contraction possible: the same IEEE operations in the same order
#endif
}

#if defined(LOCO_LANE_VECTORS) && (defined(__clang__) || __GNUC__ >= 12)
TEST_CASE("foot lock: float's packed Euler arguments (hip and knee in one vector) equal the per-joint pairs, gimbal lock too") {
    using Scalar = float;
    using mat3 = loco::scalar_traits<Scalar>::mat3;
    using V = loco::detail::pair_v<Scalar>;
    namespace d = loco::detail;
    std::mt19937_64 rng(loco_test::logged_seed(23, "packed euler"));
    std::uniform_real_distribution<double> ang(-3.1, 3.1);
    const int orders[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    auto rotation = [](const int* ax, const double* e) {
        mat3 r = mat3::Identity();
        for (int q = 0; q < 3; ++q) d::post_rotate_axis(r, ax[q], static_cast<Scalar>(e[q]));
        return r;
    };
    auto pair = [](const mat3& l, const mat3& r, V* out) {  // lanes (left, right, left, right)
        for (int q = 0; q < 9; ++q) out[q] = V{l.data()[q], r.data()[q], l.data()[q], r.data()[q]};
    };
    int mismatches = 0, gimbal_knee = 0, gimbal_ankle = 0;
    for (int trial = 0; trial < 600; ++trial) {
        const int* ax = orders[trial % 6];
        const int code = 9 * ax[0] + 3 * ax[1] + ax[2];
        mat3 R0[2], thigh[2], shin[2], R3[2];
        for (int s = 0; s < 2; ++s) {
            double e[4][3];
            for (auto& row : e)
                for (double& v : row) v = ang(rng);
            // One joint of one leg at gimbal lock (middle angle +-pi/2) on most trials, the others regular.
            const int which = trial % 4;  // 0 hip, 1 knee, 2 ankle, 3 none
            if (s == (trial / 4) % 2 && which < 3) e[which + 1][1] = (trial % 8 < 4 ? 1 : -1) * 1.5707963267948966;
            R0[s] = rotation(orders[0], e[0]);
            thigh[s] = R0[s] * rotation(ax, e[1]);
            shin[s] = thigh[s] * rotation(ax, e[2]);
            R3[s] = shin[s] * rotation(ax, e[3]);
        }
        V r0[9], t[9], sh[9], r3[9], X[9], Y[9], S[9], junk[9];
        pair(R0[0], R0[1], r0);
        pair(thigh[0], thigh[1], t);
        pair(shin[0], shin[1], sh);
        pair(R3[0], R3[1], r3);
        pair(R0[1], thigh[0], junk);  // what lanes 0, 1 of S hold does not matter
        for (int q = 0; q < 9; ++q) {
            X[q] = __builtin_shufflevector(r0[q], t[q], 0, 1, 4, 5);
            Y[q] = __builtin_shufflevector(t[q], sh[q], 0, 1, 4, 5);
            S[q] = __builtin_shufflevector(junk[q], sh[q], 0, 1, 4, 5);
        }
        d::pair_euler_args<Scalar> ref, packed;
        d::euler_args_pair3<Scalar>(code, r0, t, sh, r3, ref);
        d::euler_args_packed<Scalar>(code, X, Y, S, r3, packed);
        for (std::size_t q = 0; q < 3; ++q)
            for (std::size_t l = 0; l < 2; ++l) {
                const bool same = packed.y[0][q][l] == ref.y[0][q][l] && packed.x[0][q][l] == ref.x[0][q][l] &&      // hip
                                  packed.y[0][q][l + 2] == ref.y[1][q][l] && packed.x[0][q][l + 2] == ref.x[1][q][l] &&  // knee
                                  packed.y[2][q][l + 2] == ref.y[2][q][l] && packed.x[2][q][l + 2] == ref.x[2][q][l];    // ankle
                mismatches += same ? 0 : 1;
            }
        for (std::size_t l = 0; l < 2; ++l) {  // gimbal lock shows as x of the middle angle ~ 0
            gimbal_knee += std::abs(ref.x[1][1][l]) < 1e-3f ? 1 : 0;
            gimbal_ankle += std::abs(ref.x[2][1][l]) < 1e-3f ? 1 : 0;
        }
    }
    MESSAGE("legs at gimbal lock: knee " << gimbal_knee << ", ankle " << gimbal_ankle << "; mismatching entries " << mismatches);
    CHECK(gimbal_knee > 100);
    CHECK(gimbal_ankle > 100);
    CHECK(mismatches == 0);
}
#endif

#if defined(LOCO_LANE_VECTORS)
TEST_CASE_TEMPLATE("foot lock: the lane-wise leg IK agrees with lock_leg_ik and flags its degenerate cases", Scalar, float, double) {
    using vec3 = typename loco::scalar_traits<Scalar>::vec3;
    using V = loco::detail::pair_v<Scalar>;
    std::mt19937_64 rng(loco_test::logged_seed(11, "leg pairs"));
    std::uniform_real_distribution<double> u(-1, 1);
    auto rnd = [&](double scale) {
        return vec3(static_cast<Scalar>(scale * u(rng)), static_cast<Scalar>(scale * u(rng)), static_cast<Scalar>(scale * u(rng)));
    };
    // One call on two legs; returns the bad mask's lanes and the per-leg deltas' worst difference.
    struct leg {
        vec3 hip, knee, ankle, toe;
        Scalar d[3] = {0, 0, 0};
        Scalar reach;
    };
    auto solve = [](const leg (&g)[2], bool (&bad)[2], double& worst, int& identical) {
        V hip[3], knee[3], ank[3], toe[3], dx, dy, dz, reach, len[7];
        loco::detail::two_bone_lengths<Scalar> ls[2];
        for (std::size_t s = 0; s < 2; ++s)
            ls[s] = loco::detail::two_bone_lengths<Scalar>::from_squares(loco::detail::dot3<Scalar>(g[s].knee - g[s].hip, g[s].knee - g[s].hip),
                                                                       loco::detail::dot3<Scalar>(g[s].ankle - g[s].knee, g[s].ankle - g[s].knee));
        for (int i = 0; i < 3; ++i) {
            loco::detail::pair_load<Scalar>(hip[i], g[0].hip[i], g[1].hip[i]);
            loco::detail::pair_load<Scalar>(knee[i], g[0].knee[i], g[1].knee[i]);
            loco::detail::pair_load<Scalar>(ank[i], g[0].ankle[i], g[1].ankle[i]);
            loco::detail::pair_load<Scalar>(toe[i], g[0].toe[i], g[1].toe[i]);
        }
        loco::detail::pair_load<Scalar>(dx, g[0].d[0], g[1].d[0]);
        loco::detail::pair_load<Scalar>(dy, g[0].d[1], g[1].d[1]);
        loco::detail::pair_load<Scalar>(dz, g[0].d[2], g[1].d[2]);
        loco::detail::pair_load<Scalar>(reach, g[0].reach, g[1].reach);
        loco::detail::pair_load<Scalar>(len[0], ls[0].l1, ls[1].l1);
        loco::detail::pair_load<Scalar>(len[1], ls[0].l2, ls[1].l2);
        loco::detail::pair_load<Scalar>(len[2], ls[0].l1s, ls[1].l1s);
        loco::detail::pair_load<Scalar>(len[3], ls[0].l2s, ls[1].l2s);
        loco::detail::pair_load<Scalar>(len[4], std::abs(ls[0].l1 - ls[0].l2), std::abs(ls[1].l1 - ls[1].l2));
        loco::detail::pair_load<Scalar>(len[5], Scalar(1) / ls[0].l1s, Scalar(1) / ls[1].l1s);
        loco::detail::pair_load<Scalar>(len[6], Scalar(1) / ls[0].l2s, Scalar(1) / ls[1].l2s);
        V D1[9], D2[9];
        loco::detail::pair_terms<Scalar> T2;
        loco::detail::pair_mask<Scalar> m;
        loco::detail::lock_leg_ik_pair<Scalar>(m, hip, knee, ank, toe, dx, dy, dz, reach, len, D1, T2);
        loco::detail::pair_between_matrix<Scalar>(T2, D2);  // the knee delta as lock_leg_ik forms it
        for (std::size_t s = 0; s < 2; ++s) {
            bad[s] = m[s] != 0;
            if (bad[s]) continue;
            const auto ref = loco::detail::lock_leg_ik<Scalar>(g[s].hip, g[s].knee, g[s].ankle, g[s].toe, g[s].d, g[s].reach, ls[s]);
            for (int e = 0; e < 9; ++e) {
                const Scalar got[2] = {D1[e][s], D2[e][s]};
                const Scalar want[2] = {ref.root_delta.data()[e], ref.mid_delta.data()[e]};
                for (int q = 0; q < 2; ++q) {
                    worst = std::max(worst, std::abs(static_cast<double>(got[q]) - static_cast<double>(want[q])));
                    identical += got[q] == want[q] ? 1 : 0;
                }
            }
        }
    };
    double worst = 0;
    int identical = 0, regular = 0;
    for (int trial = 0; trial < 400; ++trial) {
        leg g[2];
        for (auto& x : g) {
            x.hip = rnd(1);
            x.knee = x.hip + vec3(0, 0, Scalar(-0.45)) + rnd(0.15);
            x.ankle = x.knee + vec3(0, 0, Scalar(-0.42)) + rnd(0.15);
            x.toe = x.ankle + vec3(Scalar(0.15), 0, Scalar(-0.05)) + rnd(0.03);
            x.d[0] = static_cast<Scalar>(0.1 * u(rng));
            x.d[1] = static_cast<Scalar>(0.1 * u(rng));
            x.d[2] = trial % 2 ? static_cast<Scalar>(0.03 * (1 + u(rng))) : Scalar(0);  // half of them lifted
            x.reach = Scalar(0.995) * ((x.knee - x.hip).norm() + (x.ankle - x.knee).norm());
        }
        bool bad[2];
        solve(g, bad, worst, identical);
        CHECK_FALSE(bad[0]);
        CHECK_FALSE(bad[1]);
        regular += (bad[0] ? 0 : 1) + (bad[1] ? 0 : 1);
    }
    const double tol = std::is_same<Scalar, float>::value ? 5e-5 : 1e-13;  // where multiply-adds are contracted
    MESSAGE("regular legs: " << identical << " of " << regular * 18 << " delta entries identical, worst " << worst);
    CHECK(worst <= tol);
#if !defined(__FMA__)
    CHECK(identical == regular * 18);
#endif
    // Degenerate cases, each in one lane next to a regular leg in the other. A straight leg with the foot pointing
    // along it and no correction: no bend plane (two_bone_ik_rotations falls back to any perpendicular) -> flagged.
    leg normal;
    normal.hip = vec3(0, Scalar(0.1), Scalar(0.9));
    normal.knee = vec3(Scalar(0.02), Scalar(0.1), Scalar(0.47));
    normal.ankle = vec3(0, Scalar(0.1), Scalar(0.05));
    normal.toe = vec3(Scalar(0.15), Scalar(0.1), 0);
    normal.d[0] = Scalar(0.03);
    normal.d[1] = Scalar(-0.01);
    normal.reach = Scalar(0.995) * ((normal.knee - normal.hip).norm() + (normal.ankle - normal.knee).norm());
    leg straight;
    straight.hip = vec3(0, 0, 1);
    straight.knee = vec3(0, 0, Scalar(0.5));
    straight.ankle = vec3(0, 0, 0);
    straight.toe = vec3(0, 0, Scalar(-0.1));
    straight.d[0] = straight.d[1] = 0;
    straight.reach = 2;
    // The thigh pointing one way and the target straight the other way at full stretch (reach not limiting): the
    // new thigh is the old one turned by a half turn (rotation_between's opposite-directions case) -> flagged.
    leg turned;
    turned.hip = vec3(0, 0, 0);
    turned.knee = vec3(Scalar(0.5), 0, 0);
    turned.ankle = vec3(Scalar(0.1), 0, 0);
    turned.toe = vec3(Scalar(0.1), 0, Scalar(-0.1));
    turned.d[0] = Scalar(-1);
    turned.d[1] = 0;
    turned.reach = 10;
    // The target on the hip: place_two_bone's invalid input -> identity deltas, as per leg (not flagged).
    leg folded;
    folded.hip = vec3(0, 0, 0);
    folded.knee = vec3(Scalar(0.4), 0, 0);
    folded.ankle = vec3(0, 0, 0);
    folded.toe = vec3(0, Scalar(0.1), 0);
    folded.d[0] = folded.d[1] = 0;
    folded.reach = 2;
    for (int lane = 0; lane < 2; ++lane) {
        for (int which = 0; which < 3; ++which) {
            const leg& odd = which == 0 ? straight : (which == 1 ? turned : folded);
            leg g[2] = {normal, normal};
            g[lane] = odd;
            bool bad[2];
            double w = 0;
            int same = 0;
            solve(g, bad, w, same);
            CAPTURE(lane);
            CAPTURE(which);
            CHECK(bad[lane] == (which != 2));
            CHECK_FALSE(bad[1 - lane]);
            CHECK(w <= tol);
        }
    }
}
#endif

TEST_CASE_TEMPLATE("foot lock: a knee that hyperextends in the animation is solved bending forward", Scalar, float, double) {
    // Captures' knees pass slightly behind the hip-ankle line at mid-stance. The walker's knees are made to do so by
    // setting each knee's flexion channel (the one that varies most over the walk) to 2 degrees the other way from its
    // usual bend; the lock must then bend the knee in front of the line, on the reference path and the fast one.
    quality_fixture<Scalar> fx;
    const auto r = run_locked(fx, k_mixed, 11.0);
    const loco::skeleton& sk = fx.lib.skeleton().hierarchy;
    const loco::semantic_map map = loco::auto_semantic_map(sk);
    int flex[2] = {-1, -1};
    double usual_sign[2] = {0, 0};
    for (int side = 0; side < 2; ++side) {
        const int knee = map.joint(side == 0 ? loco::semantic_role::left_knee : loco::semantic_role::right_knee);
        REQUIRE(knee >= 0);
        double widest = -1;
        for (int i = 0; i < sk.rotation_count(knee); ++i) {
            const auto d = static_cast<std::size_t>(sk.rotation_dof(knee, i));
            double lo = 1e9, hi = -1e9, sum = 0;
            for (const auto& row : r.off) {
                lo = std::min(lo, static_cast<double>(row[d]));
                hi = std::max(hi, static_cast<double>(row[d]));
                sum += static_cast<double>(row[d]);
            }
            if (hi - lo > widest) {
                widest = hi - lo;
                flex[side] = static_cast<int>(d);
                usual_sign[side] = sum >= 0 ? 1 : -1;
            }
        }
    }
    const Scalar hyper = Scalar(2 * 3.14159265358979323846 / 180);
    using access = loco::detail::foot_lock_access;
    using path = loco::detail::foot_lock_path;
    loco::controller_context<Scalar> ctx;
    REQUIRE(fx.ctrl->resize(ctx));
    loco::foot_lock_state<Scalar> st_ref, st_fast;
    std::vector<Scalar> ch(fx.lib.dof_count(), Scalar(0));
    loco::root_transform<Scalar> root;
    const Scalar dt = Scalar(1) / 60;
    int solved = 0, behind_animated = 0, behind_ref = 0, behind_fast = 0;
    for (std::size_t f = 0; f < 11 * 60; ++f) {
        const double t = static_cast<double>(f) / 60;
        segment c = k_mixed.front();
        for (const auto& s : k_mixed)
            if (s.t <= t) c = s;
        const auto rep = fx.ctrl->step(ctx, dt, {{Scalar(c.v), Scalar(c.omega), Scalar(c.v_lateral)}}, loco::span<Scalar>(ch), root);
        for (int side = 0; side < 2; ++side)
            ch[static_cast<std::size_t>(flex[side])] = static_cast<Scalar>(-usual_sign[side]) * hyper;
        std::vector<Scalar> a = ch, e = ch;
        const auto ra = access::apply_path<path::reference>(*fx.lock, st_ref, rep.blend, rep.phase, dt, root, loco::span<Scalar>(a));
        access::apply_path<path::automatic>(*fx.lock, st_fast, rep.blend, rep.phase, dt, root, loco::span<Scalar>(e));
        for (int side = 0; side < 2; ++side) {
            if (ra.mode[static_cast<std::size_t>(side)] == loco::foot_lock_mode::free) continue;
            // Signed distance of the knee in front of the hip-ankle line, along the foot's forward direction.
            auto front = [&](const std::vector<Scalar>& row, Scalar& bend) {
                const auto p = fx.lock->foot_points(side, root, loco::span<const Scalar>(row));
                const auto axis = (p.ankle - p.hip).normalized();
                auto off = (p.knee - p.hip).eval();
                off -= axis * axis.dot(off);
                auto foot = (p.toe - p.ankle).eval();
                foot -= axis * axis.dot(foot);
                bend = off.norm();
                return static_cast<double>(off.dot(foot.normalized()));
            };
            Scalar bend_anim = 0, bend_ref = 0, bend_fast = 0;
            const double fa = front(ch, bend_anim), fr = front(a, bend_ref), fe = front(e, bend_fast);
            if (bend_ref < Scalar(0.01)) continue;  // nearly straight: no side to speak of
            ++solved;
            behind_animated += fa < 0 ? 1 : 0;
            behind_ref += fr < 0 ? 1 : 0;
            behind_fast += fe < 0 ? 1 : 0;
        }
    }
    MESSAGE(solved << " locked frames with the knee bent by 1 cm or more; animated knee behind the line in "
                   << behind_animated << ", solved knee behind in " << behind_ref << " (reference) and " << behind_fast
                   << " (fast)");
    CHECK(solved > 50);
    CHECK(behind_animated == solved);
    CHECK(behind_ref == 0);
    CHECK(behind_fast == 0);
}
