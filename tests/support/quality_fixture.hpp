// Test helper for tests/quality: a small library built from synthetic-walker clips (offline/synthetic_walker.hpp +
// offline/library_builder.hpp), its control space, a controller and the foot lock.
#ifndef LOCO_TESTS_QUALITY_FIXTURE_HPP
#define LOCO_TESTS_QUALITY_FIXTURE_HPP

#include <loco/offline/library_builder.hpp>
#include <loco/offline/synthetic_walker.hpp>
#include <loco/runtime/control_space.hpp>
#include <loco/runtime/controller.hpp>
#include <loco/runtime/foot_lock.hpp>

#include <doctest/doctest.h>

#include <memory>
#include <string>
#include <vector>

namespace loco_test {

// Straight walks, curves both ways, side steps both ways: a 3-D control space with an inside.
inline std::vector<loco::offline::synthetic_spec> quality_clip_set() {
    using loco::offline::walker_command;
    return {{"straight_0.6", walker_command{0.6, 0, 0}},      {"straight_1.0", walker_command{1.0, 0, 0}},
            {"straight_1.4", walker_command{1.4, 0, 0}},      {"curve_left_0.8", walker_command{0.8, 0.4, 0}},
            {"curve_left_1.4", walker_command{1.4, 0.7, 0}},  {"curve_right_0.8", walker_command{0.8, -0.4, 0}},
            {"curve_right_1.4", walker_command{1.4, -0.7, 0}}, {"side_left_0.3", walker_command{0, 0, 0.3}},
            {"side_right_0.3", walker_command{0, 0, -0.3}},    {"diag_left_1.0", walker_command{0.9, 0, 0.42}},
            {"diag_right_1.0", walker_command{0.9, 0, -0.42}}};
}

template <class Scalar>
loco::motion_library<Scalar> quality_library() {
    std::vector<loco::offline::synthetic_clip> clips;
    for (const auto& s : quality_clip_set()) {
        auto c = loco::offline::synthesize_walk(s.command, s.name);
        REQUIRE_MESSAGE(c.ok(), c.err().to_string());
        clips.push_back(std::move(*c));
    }
    std::vector<loco::offline::builder_clip> in;
    for (const auto& c : clips) {
        loco::offline::builder_clip b;
        b.name = c.name;
        b.clip = &c.clip;
        in.push_back(b);
    }
    auto lib = loco::offline::build_library<Scalar>(in);
    REQUIRE_MESSAGE(lib.ok(), lib.err().to_string());
    return std::move(lib).value();
}

template <class Scalar>
struct quality_fixture {
    loco::motion_library<Scalar> lib;
    std::unique_ptr<loco::control_space<Scalar>> space;
    std::unique_ptr<loco::controller<Scalar>> ctrl;
    std::unique_ptr<loco::foot_lock<Scalar>> lock;

    explicit quality_fixture(const loco::controller_options<Scalar>& co = {}, const loco::foot_lock_options<Scalar>& fo = {})
        : lib(quality_library<Scalar>()) {
        auto s = loco::control_space<Scalar>::build(lib);
        REQUIRE_MESSAGE(s.ok(), s.err().to_string());
        space = std::make_unique<loco::control_space<Scalar>>(std::move(s).value());
        ctrl = std::make_unique<loco::controller<Scalar>>(lib, *space, co);
        auto f = loco::foot_lock<Scalar>::create(lib, fo);
        REQUIRE_MESSAGE(f.ok(), f.err().to_string());
        lock = std::make_unique<loco::foot_lock<Scalar>>(std::move(f).value());
    }
};

}  // namespace loco_test

#endif
