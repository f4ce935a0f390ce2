// Streaming a walk to disk holds memory bounded by one frame: once the first frame has sized the line buffers,
// stepping the controller and writing BVH + trace rows allocates nothing, however long the walk (counted with a
// replacement operator new; this file is an executable of its own).
#include <loco/io/motion_output.hpp>
#include <loco/io/recording.hpp>

#include "runtime/controller_fixture.hpp"
#include "support/alloc_counter.hpp"
#include "support/temp_dir.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {
std::string alloc_tmp() {
    static const std::string dir = loco_test::make_temp_dir("motion_output_alloc");
    return dir;
}
}  // namespace

TEST_CASE("recording_stream_writer: frames 2..N allocate nothing, and the buffers stay one frame long") {
    loco_test::walker_fixture<double> w(loco_test::analytic_options{});
    const std::size_t frames = 20000;  // 333 s at 60 fps; the in-memory recording would hold ~15 MB
    const std::string bvh = alloc_tmp() + "/long.bvh", csv = alloc_tmp() + "/long.csv";
    loco::recording_stream_writer<double> out;
    REQUIRE(out.open(w.lib, frames, 1.0 / 60, bvh, csv).ok());
    std::vector<double> row(w.lib.dof_count());
    auto step = [&](std::size_t f) {
        const double t = static_cast<double>(f) / 60;
        const std::array<double, 3> in{{1.0 + 0.4 * std::sin(0.3 * t), 0.5 * std::sin(0.2 * t), 0.1 * std::cos(0.25 * t)}};
        const auto fr = loco::step_frame(*w.ctrl, w.ctx, 1.0 / 60, in, loco::span<double>(row), t + 1.0 / 60);
        return out.write_frame(fr, loco::span<const double>(row)).ok();
    };
    REQUIRE(step(0));
    const std::size_t capacity_after_one = out.buffer_capacity();
    const long before = loco_test::allocation_count();
    loco_test::reset_largest_allocation();
    bool all_ok = true;
    for (std::size_t f = 1; f < frames; ++f) all_ok = step(f) && all_ok;
    const long allocations = loco_test::allocation_count() - before;
    CHECK(all_ok);
    CHECK(allocations == 0);
    CHECK(loco_test::largest_allocation() == 0);
    // One BVH line (26 values of at most ~17 bytes) plus one trace row: a few KB at most, whatever `frames` is.
    CHECK(out.buffer_capacity() < 4096);
    CHECK(out.buffer_capacity() >= capacity_after_one);
    REQUIRE(out.finish().ok());
    auto text = loco::read_text_file(bvh);
    REQUIRE(text.ok());
    CHECK(text->size() > 100 * frames);  // the bytes went to the file, not to memory
    // The counter sees allocations (the check above could fail): a recording of the same walk grows.
    loco::motion_recording<double> rec;
    const long rec_before = loco_test::allocation_count();
    for (std::size_t f = 0; f < 100; ++f) loco::record_step(*w.ctrl, w.ctx, 1.0 / 60, {{1.0, 0.0, 0.0}}, rec, 0.0);
    CHECK(loco_test::allocation_count() > rec_before);
}
