// Test helpers for the glTF tests: the synthetic library and recordings of it, the folder the glTF files go to.
#ifndef LOCO_TESTS_IO_GLTF_FIXTURE_HPP
#define LOCO_TESTS_IO_GLTF_FIXTURE_HPP

#include <loco/io/gltf.hpp>
#include <loco/io/recording.hpp>
#include <loco/offline/synthetic_library.hpp>
#include <loco/runtime/control_space.hpp>
#include <loco/runtime/controller.hpp>
#include <loco/runtime/foot_lock.hpp>

#include "support/test_support.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <sys/stat.h>

namespace loco_test {

// Where glTF files written by the tests go: $LOCO_GLTF_OUT_DIR (created; .ci/steps/gltf.sh runs the Khronos validator
// on everything in it afterwards), else a fresh temporary folder.
inline std::string gltf_out_dir() {
    static const std::string dir = [] {
        if (const char* e = std::getenv("LOCO_GLTF_OUT_DIR"); e && *e) {
            ::mkdir(e, 0777);
            REQUIRE(is_directory(e));
            return std::string(e);
        }
        char t[] = "/tmp/loco_test_gltf_XXXXXX";
        const char* d = ::mkdtemp(t);
        REQUIRE(d != nullptr);
        return std::string(d);
    }();
    return dir;
}

inline bool file_exists(const std::string& p) {
    struct stat st {};
    return ::stat(p.c_str(), &st) == 0;
}

// The synthetic walker library (built once per scalar type) with its control space.
template <class Scalar>
struct gltf_synthetic {
    loco::motion_library<Scalar> lib;
    loco::control_space<Scalar> space;
};

template <class Scalar>
const gltf_synthetic<Scalar>& gltf_synthetic_library() {
    static const std::unique_ptr<gltf_synthetic<Scalar>> s = [] {
        auto lib = loco::offline::build_synthetic_library<Scalar>();
        REQUIRE(lib.ok());
        auto p = std::make_unique<gltf_synthetic<Scalar>>();
        p->lib = std::move(lib).value();
        auto sp = loco::control_space<Scalar>::build(p->lib);
        REQUIRE(sp.ok());
        p->space = std::move(sp).value();
        return p;
    }();
    return *s;
}

// `seconds` of walking at `fps` (foot lock on): speeding up, curving left then right, a side step; deterministic.
template <class Scalar>
loco::motion_recording<Scalar> gltf_walk(double seconds, double fps, const std::string& name = "walker") {
    const auto& s = gltf_synthetic_library<Scalar>();
    loco::controller_options<Scalar> co;
    co.foot_lock.enabled = true;
    auto c = loco::foot_locked_controller<Scalar>::create(s.lib, s.space, co);
    REQUIRE(c.ok());
    loco::controller_context<Scalar> ctx;
    c->resize(ctx);
    loco::motion_recording<Scalar> rec;
    rec.name = name;
    rec.frame_time = 1.0 / fps;
    const auto frames = static_cast<std::size_t>(std::llround(seconds * fps));
    for (std::size_t f = 0; f < frames; ++f) {
        const double t = static_cast<double>(f) / fps;
        const double u = std::fmod(t, 12.0);
        std::array<Scalar, 3> in{{Scalar(0.8 + 0.4 * std::sin(0.5 * t)), Scalar(0), Scalar(0)}};
        if (u > 3 && u < 6) in[1] = Scalar(0.5);
        if (u > 7 && u < 9) in[1] = Scalar(-0.6);
        if (u > 10) in[2] = Scalar(0.2);
        loco::record_step(c.value(), ctx, static_cast<Scalar>(1.0 / fps), in, rec, t + 1.0 / fps);
    }
    return rec;
}

}  // namespace loco_test

#endif
