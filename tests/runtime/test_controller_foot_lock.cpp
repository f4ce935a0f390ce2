// controller_options::foot_lock: the controller applies the foot lock inside step(). Checked against the job of
// runtime/foot_lock.hpp run by hand after a lock-off step (the same bits, the same report), the lock state kept in
// and reset with the context, advance() between steps (level of detail) keeping feet locked and releases going, and
// create() / the constructor on a library the lock cannot work with, the plain controller (no foot lock compiled in)
// refusing the option and stepping as the foot-locked one with the lock off; on the CMU 16 clips (when the mocap folder is
// present), the mixed script's turn on the spot walks (docs/quality.md's stances rule).
#include <loco/offline/quality.hpp>
#include <loco/runtime/controller.hpp>
#include <loco/runtime/foot_lock.hpp>

#include "support/clip_library.hpp"
#include "support/quality_fixture.hpp"
#include "support/test_support.hpp"

#include <doctest/doctest.h>

#if defined(__SSE2__)
#include <xmmintrin.h>
#endif

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

namespace {

using loco_test::quality_fixture;

// A mixed command at frame f (60 fps): straight, side step, curves both ways, fast straight.
template <class Scalar>
std::array<Scalar, 3> command(std::size_t f) {
    const double t = static_cast<double>(f) / 60;
    if (t < 3) return {{Scalar(1.0), Scalar(0), Scalar(0)}};
    if (t < 5) return {{Scalar(0.3), Scalar(0), Scalar(0.3)}};
    if (t < 7) return {{Scalar(1.3), Scalar(0.6), Scalar(0)}};
    if (t < 9) return {{Scalar(0.8), Scalar(-0.4), Scalar(0)}};
    return {{Scalar(1.4), Scalar(0), Scalar(0)}};
}

template <class Scalar>
bool same_report(const loco::foot_lock_report<Scalar>& a, const loco::foot_lock_report<Scalar>& b) {
    return a.applied == b.applied && a.mode == b.mode && a.stance == b.stance && a.correction == b.correction &&
           a.released == b.released && a.paired == b.paired;
}

}  // namespace

TEST_CASE_TEMPLATE("controller foot lock: step() with the option gives the bits of a lock-off step + foot_lock::apply", Scalar,
                   float, double) {
    quality_fixture<Scalar> fx;  // its controller: lock off; its foot lock: default options
    loco::controller_options<Scalar> co;
    co.foot_lock.enabled = true;
    auto on = loco::foot_locked_controller<Scalar>::create(fx.lib, *fx.space, co);
    REQUIRE_MESSAGE(on.ok(), on.err().to_string());
    CHECK(on->foot_lock_enabled());
    CHECK(on->foot_lock_error().empty());
    CHECK_FALSE(fx.ctrl->foot_lock_enabled());

    loco::controller_context<Scalar> ca, cb;
    REQUIRE(fx.ctrl->resize(ca));
    REQUIRE(on->resize(cb));
    loco::foot_lock_state<Scalar> fls;
    std::vector<Scalar> cha(fx.lib.dof_count(), Scalar(0)), chb(fx.lib.dof_count(), Scalar(0));
    loco::root_transform<Scalar> ra, rb;
    const Scalar dt = Scalar(1) / Scalar(60);
    std::size_t locked = 0, differs_from_off = 0, mismatches = 0, report_mismatches = 0;
    for (std::size_t f = 0; f < 720; ++f) {
        if (f == 400) {  // a teleport: both walkers reset; the job's state is reset by hand, the context's by reset()
            ca.reset({1, 2, 0.5});
            cb.reset({1, 2, 0.5});
            fls.reset();
            CHECK_FALSE(cb.foot_lock().started);
        }
        const auto a = fx.ctrl->step(ca, dt, command<Scalar>(f), loco::span<Scalar>(cha), ra);
        const std::vector<Scalar> unlocked = cha;
        const auto la = fx.lock->apply(fls, a.blend, a.registered_phase, dt, ra, loco::span<Scalar>(cha));
        const auto b = on->step(cb, dt, command<Scalar>(f), loco::span<Scalar>(chb), rb);
        CHECK_FALSE(a.foot_lock.applied);  // lock off: nothing reported
        mismatches += cha == chb ? 0 : 1;
        report_mismatches += same_report(la, b.foot_lock) ? 0 : 1;
        differs_from_off += chb == unlocked ? 0 : 1;
        locked += b.foot_lock.mode[0] == loco::foot_lock_mode::locked ? 1 : 0;
        CHECK(ra.position == rb.position);  // the lock never moves the root
    }
    MESSAGE("locked left-foot frames " << locked << ", frames the lock changed " << differs_from_off);
    CHECK(mismatches == 0);
    CHECK(report_mismatches == 0);
    CHECK(locked > 200);            // the option really locks...
    CHECK(differs_from_off > 300);  // ...and really changes the pose
    CHECK(cb.foot_lock().started);
}

#if defined(__SSE2__) && defined(LOCO_LANE_VECTORS)
// The fast path's property (runtime/detail/): the plain reference path (LOCO_NO_LANE_VECTORS) makes no such promise.
TEST_CASE_TEMPLATE("controller foot lock: the per-frame path computes no subnormal number (x86 MXCSR flags)", Scalar, float,
                   double) {
    // A subnormal result or operand costs a microcode assist of ~100 cycles on x86 (without flush-to-zero); the
    // synthetic walker's knees have channels of ~1e-18 rad, whose cubes are subnormal floats. The MXCSR's sticky
    // underflow (UE) and denormal-operand (DE) flags over 720 steps with the lock on must stay clear.
    quality_fixture<Scalar> fx;
    loco::controller_options<Scalar> co;
    co.foot_lock.enabled = true;
    auto on = loco::foot_locked_controller<Scalar>::create(fx.lib, *fx.space, co);
    REQUIRE_MESSAGE(on.ok(), on.err().to_string());
    loco::controller_context<Scalar> ctx;
    REQUIRE(on->resize(ctx));
    std::vector<Scalar> ch(fx.lib.dof_count(), Scalar(0));
    loco::root_transform<Scalar> root;
    const Scalar dt = Scalar(1) / Scalar(60);
    std::size_t solved = 0;
    constexpr unsigned ue = 1u << 4, de = 1u << 1;
    _mm_setcsr(_mm_getcsr() & ~(ue | de));
    for (std::size_t f = 0; f < 720; ++f) {
        const auto rep = on->step(ctx, dt, command<Scalar>(f), loco::span<Scalar>(ch), root);
        solved += rep.foot_lock.mode[0] != loco::foot_lock_mode::free ? 1 : 0;
    }
    const unsigned flags = _mm_getcsr() & (ue | de);
    MESSAGE("MXCSR underflow " << ((flags & ue) != 0) << ", denormal operand " << ((flags & de) != 0) << " over 720 steps, "
                               << solved << " with the left foot locked or fading");
    CHECK(solved > 200);
    CHECK((flags & ue) == 0);
    CHECK((flags & de) == 0);
}
#endif

TEST_CASE_TEMPLATE("controller foot lock: a copied context carries the lock; with advance() between steps feet stay locked",
                   Scalar, float, double) {
    quality_fixture<Scalar> fx;
    loco::controller_options<Scalar> co;
    co.foot_lock.enabled = true;
    const loco::foot_locked_controller<Scalar> on(fx.lib, *fx.space, co);
    REQUIRE(on.foot_lock_enabled());
    loco::controller_context<Scalar> c;
    REQUIRE(on.resize(c));
    std::vector<Scalar> ch(fx.lib.dof_count(), Scalar(0));
    loco::root_transform<Scalar> root;
    const Scalar dt = Scalar(1) / Scalar(60);
    for (std::size_t f = 0; f < 90; ++f) on.step(c, dt, command<Scalar>(f), loco::span<Scalar>(ch), root);
    REQUIRE(c.foot_lock().started);
    // A copy continues exactly like the original.
    {
        loco::controller_context<Scalar> copy(c);
        std::vector<Scalar> ch1 = ch, ch2 = ch;
        loco::root_transform<Scalar> r1 = root, r2 = root;
        for (std::size_t f = 90; f < 150; ++f) {
            on.step(c, dt, command<Scalar>(f), loco::span<Scalar>(ch1), r1);
            on.step(copy, dt, command<Scalar>(f), loco::span<Scalar>(ch2), r2);
        }
        CHECK(ch1 == ch2);
        ch = ch1;
        root = r1;
    }
    // Level of detail: a pose every second frame (advance() in between, as crowd::set_pose_interval(2) does). A foot
    // locked at two consecutive pose frames stays on its anchor; stances that end between pose frames still release.
    const double tol = 1e-3;  // m
    double worst = 0;
    std::size_t held = 0, releases_in_advance = 0;
    std::array<bool, 2> was_locked{{false, false}};
    for (std::size_t f = 150; f < 720; ++f) {
        if (f % 2 == 1) {
            const auto before = c.foot_lock();
            const auto r = on.advance(c, dt, command<Scalar>(f), root);
            CHECK_FALSE(r.foot_lock.applied);
            for (std::size_t si = 0; si < 2; ++si)
                if (before.feet[si].mode == loco::foot_lock_mode::locked && c.foot_lock().feet[si].mode != loco::foot_lock_mode::locked) {
                    ++releases_in_advance;
                    CHECK(c.foot_lock().feet[si].mode == loco::foot_lock_mode::releasing);
                    CHECK(c.foot_lock().feet[si].last_release == loco::foot_lock_release::stance_end);
                }
            continue;
        }
        const auto before = c.foot_lock();
        const auto r = on.step(c, dt, command<Scalar>(f), loco::span<Scalar>(ch), root);
        REQUIRE(r.foot_lock.applied);
        for (std::size_t si = 0; si < 2; ++si) {
            const auto& ft = c.foot_lock().feet[si];
            const bool locked = r.foot_lock.mode[si] == loco::foot_lock_mode::locked;
            if (locked && was_locked[si] && before.feet[si].mode == loco::foot_lock_mode::locked &&
                before.feet[si].toe_support == ft.toe_support) {
                const auto p = fx.lock->foot_points(static_cast<int>(si), root, loco::span<const Scalar>(ch));
                const auto& sp = ft.toe_support ? p.toe : p.heel;
                worst = std::max(worst, std::hypot(static_cast<double>(sp.x() - ft.anchor[0]), static_cast<double>(sp.y() - ft.anchor[1])));
                ++held;
            }
            was_locked[si] = locked;
        }
    }
    MESSAGE("pose every 2nd frame: " << held << " held foot frames, worst " << worst << " m from the anchor, "
                                     << releases_in_advance << " releases started in advance()");
    CHECK(held > 100);
    CHECK(worst < tol);
    CHECK(releases_in_advance > 2);
}

TEST_CASE_TEMPLATE("controller foot lock: a library without a skeleton hierarchy: create() fails, the constructor leaves it off",
                   Scalar, float, double) {
    quality_fixture<Scalar> fx;
    auto d = fx.lib.data();
    d.skeleton.hierarchy = loco::skeleton();
    auto bare = loco::motion_library<Scalar>::create(d);
    REQUIRE(bare.ok());
    auto space = loco::control_space<Scalar>::build(*bare);
    REQUIRE(space.ok());
    loco::controller_options<Scalar> co;
    co.foot_lock.enabled = true;
    auto c = loco::foot_locked_controller<Scalar>::create(*bare, *space, co);
    REQUIRE_FALSE(c.ok());
    CHECK(c.err().message.find("hierarchy") != std::string::npos);
    // Bad options are reported too.
    co.foot_lock.max_reach = Scalar(2);
    auto c2 = loco::foot_locked_controller<Scalar>::create(fx.lib, *fx.space, co);
    REQUIRE_FALSE(c2.ok());
    CHECK(c2.err().message.find("max_reach") != std::string::npos);
    co.foot_lock = {};
    co.foot_lock.enabled = true;
    // The constructor keeps going without the lock, says why, and steps exactly like a lock-off controller.
    const loco::foot_locked_controller<Scalar> ctor(*bare, *space, co);
    CHECK_FALSE(ctor.foot_lock_enabled());
    CHECK(ctor.foot_lock_error().find("hierarchy") != std::string::npos);
    const loco::foot_locked_controller<Scalar> off(*bare, *space);
    loco::controller_context<Scalar> x, y;
    REQUIRE(ctor.resize(x));
    REQUIRE(off.resize(y));
    std::vector<Scalar> cx(bare->dof_count(), Scalar(0)), cy(bare->dof_count(), Scalar(0));
    loco::root_transform<Scalar> rx, ry;
    for (std::size_t f = 0; f < 120; ++f) {
        const auto r = ctor.step(x, Scalar(1) / Scalar(60), command<Scalar>(f), loco::span<Scalar>(cx), rx);
        off.step(y, Scalar(1) / Scalar(60), command<Scalar>(f), loco::span<Scalar>(cy), ry);
        CHECK_FALSE(r.foot_lock.applied);
    }
    CHECK(cx == cy);
}

TEST_CASE_TEMPLATE("controller foot lock: the plain controller has none; with the lock off both types write the same bits",
                   Scalar, float, double) {
    quality_fixture<Scalar> fx;
    static_assert(!loco::controller<Scalar>::has_foot_lock && loco::foot_locked_controller<Scalar>::has_foot_lock);
    loco::controller_options<Scalar> co;
    co.foot_lock.enabled = true;
    auto c = loco::controller<Scalar>::create(fx.lib, *fx.space, co);
    REQUIRE_FALSE(c.ok());
    CHECK(c.err().code == loco::error_code::unsupported);
    CHECK(c.err().message.find("foot_locked_controller") != std::string::npos);
    const loco::controller<Scalar> ctor(fx.lib, *fx.space, co);
    CHECK_FALSE(ctor.foot_lock_enabled());
    CHECK(ctor.foot_lock_error() == c.err().message);
    // A walk that curves, side-steps and stops, with advance() frames between steps (the level-of-detail path).
    const loco::controller<Scalar> plain(fx.lib, *fx.space);
    const loco::foot_locked_controller<Scalar> off(fx.lib, *fx.space);
    loco::controller_context<Scalar> x, y;
    REQUIRE(plain.resize(x));
    REQUIRE(off.resize(y));
    std::vector<Scalar> cx(fx.lib.dof_count(), Scalar(0)), cy(fx.lib.dof_count(), Scalar(0));
    loco::root_transform<Scalar> rx, ry;
    bool same = true;
    for (std::size_t f = 0; f < 700; ++f) {
        const Scalar dt = Scalar(1) / Scalar(60);
        if (f % 7 == 3) {
            plain.advance(x, dt, command<Scalar>(f), rx);
            off.advance(y, dt, command<Scalar>(f), ry);
        } else {
            plain.step(x, dt, command<Scalar>(f), loco::span<Scalar>(cx), rx);
            off.step(y, dt, command<Scalar>(f), loco::span<Scalar>(cy), ry);
        }
        same = same && cx == cy && rx.position == ry.position && rx.rotation.coeffs() == ry.rotation.coeffs() &&
               x.phase() == y.phase();
    }
    CHECK(same);
}

TEST_CASE("controller foot lock: on CMU 16 the mixed script's turn on the spot still steps (the stances rule)") {
    // The turn on the spot lies outside the hull and projects onto about 76 % standing with one turn cycle: its small
    // steps rise as the clips' steps do (foot_lock::swing_height), so the output pose shows one stance per foot and
    // cycle, not one long contact. The library as make_quality_md.py builds it (loco build defaults, 16_33 left out).
    const std::string dir = loco_test::mocap_dir();
    if (dir.empty()) {
        MESSAGE("SKIPPED: mocap folder not found (set LOCO_MOCAP_DIR); the CMU 16 mixed script not run");
        return;
    }
    namespace off = loco::offline;
    const auto files = loco_test::bvh_files(dir + "/cmu16_retarget30", "16_33");
    REQUIRE(!files.empty());
    const auto b = loco_test::build_as_tool(files);
    std::vector<off::motion_measures> raw;
    for (const auto& c : b.clips) {
        auto m = off::measure_motion(c, "raw");
        REQUIRE_MESSAGE(m.ok(), m.err().to_string());
        raw.push_back(std::move(*m));
    }
    const off::raw_baseline base = off::baseline_of(raw);
    auto space = loco::control_space<double>::build(b.lib, loco::control_space_options_for(b.lib));
    REQUIRE_MESSAGE(space.ok(), space.err().to_string());
    loco::controller_options<double> co;
    co.foot_lock.enabled = true;
    auto ctrl = loco::foot_locked_controller<double>::create(b.lib, *space, co);
    REQUIRE_MESSAGE(ctrl.ok(), ctrl.err().to_string());
    const auto scripts = off::standard_scripts();
    const off::command_script* s = off::find_script(scripts, "mixed");
    REQUIRE(s != nullptr);
    auto recs = off::run_script(*ctrl, *s);
    REQUIRE_MESSAGE(recs.ok(), recs.err().to_string());
    const auto& rec = recs->front();
    auto q = off::measure_motion(off::quality_motion(rec, b.lib.skeleton().hierarchy), "mixed", &s->commands, rec.frame_time);
    REQUIRE_MESSAGE(q.ok(), q.err().to_string());
    const auto rules = off::grade_motion(*q, base);
    const auto& st = rules[static_cast<std::size_t>(off::quality_rule::stances)];
    MESSAGE("CMU 16 mixed: " << q->gait.cycles << " cycles, stances " << q->gait.foot[0].stances << " / " << q->gait.foot[1].stances
                             << ", skating " << q->skating.overall << " cm/s; " << st.detail);
    CHECK_MESSAGE(st.pass, st.detail);
    CHECK(rules[static_cast<std::size_t>(off::quality_rule::pops)].pass);
}
