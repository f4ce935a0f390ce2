// io/motion_output.hpp and io/output_file.hpp: the streamed BVH and CSV trace are byte for byte what the in-memory
// writers give for the same walk, and a failed write leaves nothing under the target's name.
#include <loco/io/motion_output.hpp>
#include <loco/io/output_file.hpp>
#include <loco/io/recording.hpp>

#include "runtime/controller_fixture.hpp"
#include "support/temp_dir.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <unistd.h>

namespace {

std::string motion_output_tmp() {
    static const std::string dir = loco_test::make_temp_dir("motion_output");
    return dir;
}

std::string slurp(const std::string& path) {
    auto t = loco::read_text_file(path);
    REQUIRE_MESSAGE(t.ok(), t.err().to_string());
    return *t;
}

bool exists(const std::string& path) { return ::access(path.c_str(), F_OK) == 0; }

// No temporary of output_file is left in the folder for `target`.
bool no_partial_for(const std::string& target) {
    for (int n = 0; n < 3; ++n)
        if (exists(target + ".partial" + std::to_string(n))) return false;
    return true;
}

// The input of frame f: a walk that speeds up, turns both ways and side-steps (crosses several cells).
template <class Scalar>
std::array<Scalar, 3> walk_input(std::size_t f) {
    const double t = static_cast<double>(f) / 60;
    return {{static_cast<Scalar>(1.0 + 0.4 * std::sin(0.3 * t)), static_cast<Scalar>(0.6 * std::sin(0.17 * t)),
             static_cast<Scalar>(0.2 * std::cos(0.23 * t))}};
}

template <class Scalar>
void check_stream_matches_memory() {
    loco_test::analytic_options opt;
    opt.joint_channels = 11;  // a last joint with 2 channels: rows are not multiples of 3
    const std::size_t frames = 1500;
    const Scalar dt = Scalar(1) / Scalar(60);
    // Walk 1, kept in memory.
    loco_test::walker_fixture<Scalar> a(opt);
    loco::motion_recording<Scalar> rec;
    rec.frame_time = 1.0 / 60;
    for (std::size_t f = 0; f < frames; ++f) loco::record_step(*a.ctrl, a.ctx, dt, walk_input<Scalar>(f), rec, static_cast<double>(f + 1) / 60);
    // Walk 2, the same inputs on a fresh controller, streamed frame by frame.
    loco_test::walker_fixture<Scalar> b(opt);
    const std::string tag = sizeof(Scalar) == 4 ? "float" : "double";
    const std::string bvh = motion_output_tmp() + "/stream_" + tag + ".bvh", csv = motion_output_tmp() + "/stream_" + tag + ".csv";
    loco::recording_stream_writer<Scalar> w;
    REQUIRE(w.open(b.lib, frames, 1.0 / 60, bvh, csv).ok());
    std::vector<Scalar> row(b.lib.dof_count(), Scalar(7));  // garbage: step_frame must zero it
    for (std::size_t f = 0; f < frames; ++f) {
        const auto fr = loco::step_frame(*b.ctrl, b.ctx, dt, walk_input<Scalar>(f), loco::span<Scalar>(row),
                                         static_cast<double>(f + 1) / 60);
        REQUIRE(w.write_frame(fr, loco::span<const Scalar>(row)).ok());
    }
    CHECK_FALSE(exists(bvh));  // nothing under the target's name before finish()
    REQUIRE(w.finish().ok());
    CHECK(no_partial_for(bvh));
    CHECK(no_partial_for(csv));

    auto clip = loco::recording_to_clip(rec, a.lib);
    REQUIRE(clip.ok());
    const std::string memory_bvh = loco::write_bvh(*clip);
    const std::string streamed_bvh = slurp(bvh);
    CHECK(streamed_bvh == memory_bvh);
    CHECK(slurp(csv) == loco::trace_csv(rec));
    // The file writers of a kept recording stream too: same bytes.
    const std::string kept = motion_output_tmp() + "/kept_" + tag + ".bvh", kept_csv = motion_output_tmp() + "/kept_" + tag + ".csv";
    REQUIRE(loco::write_recording_bvh(kept, rec, a.lib).ok());
    REQUIRE(loco::write_trace_csv(kept_csv, rec).ok());
    CHECK(slurp(kept) == memory_bvh);
    CHECK(slurp(kept_csv) == loco::trace_csv(rec));
    // And what was written reads back with the declared frame count.
    auto back = loco::read_bvh(streamed_bvh);
    REQUIRE_MESSAGE(back.ok(), back.err().to_string());
    CHECK(back->frame_count() == frames);
}

}  // namespace

TEST_CASE("recording_stream_writer: streamed BVH and trace are byte-identical to the in-memory writers (double, float)") {
    check_stream_matches_memory<double>();
    check_stream_matches_memory<float>();
}

TEST_CASE("bvh_stream_writer: a wrong frame count or row leaves no file, and an existing target is untouched") {
    loco_test::analytic_options opt;
    const auto lib = loco_test::analytic_library<double>(opt);
    const loco::skeleton& s = lib.skeleton().hierarchy;
    const std::vector<double> row(static_cast<std::size_t>(s.dof_count()), 0.25);
    const std::string target = motion_output_tmp() + "/existing.bvh";
    REQUIRE(loco::write_file_atomically(target, "precious").ok());

    {  // Fewer frames than declared: finish() fails, the old file stays.
        loco::bvh_stream_writer w;
        REQUIRE(w.open(target, s, 3, 1.0 / 30).ok());
        REQUIRE(w.write_frame(loco::span<const double>(row)).ok());
        REQUIRE(w.write_frame(loco::span<const double>(row)).ok());
        auto r = w.finish();
        REQUIRE_FALSE(r.ok());
        CHECK(r.err().message.find("2 frames written, 3 declared") != std::string::npos);
        CHECK(r.err().file == target);
    }
    CHECK(slurp(target) == "precious");
    CHECK(no_partial_for(target));
    {  // More frames than declared.
        loco::bvh_stream_writer w;
        REQUIRE(w.open(target, s, 1, 1.0 / 30).ok());
        REQUIRE(w.write_frame(loco::span<const double>(row)).ok());
        auto r = w.write_frame(loco::span<const double>(row));
        REQUIRE_FALSE(r.ok());
        CHECK(r.err().message.find("more frames than the 1 declared") != std::string::npos);
        CHECK_FALSE(w.finish().ok());  // the stream was dropped with the error
    }
    CHECK(slurp(target) == "precious");
    CHECK(no_partial_for(target));
    {  // A row of the wrong width.
        loco::bvh_stream_writer w;
        REQUIRE(w.open(target, s, 1, 1.0 / 30).ok());
        const std::vector<double> short_row(row.size() - 1, 0.0);
        CHECK_FALSE(w.write_frame(loco::span<const double>(short_row)).ok());
    }
    CHECK(slurp(target) == "precious");
    {  // Abandoned (an early return): the destructor removes the temporary.
        loco::bvh_stream_writer w;
        REQUIRE(w.open(target, s, 1, 1.0 / 30).ok());
        CHECK(exists(target + ".partial0"));
    }
    CHECK(no_partial_for(target));
    CHECK(slurp(target) == "precious");
    {  // The right count replaces the target in one step.
        loco::bvh_stream_writer w;
        REQUIRE(w.open(target, s, 1, 1.0 / 30).ok());
        REQUIRE(w.write_frame(loco::span<const double>(row)).ok());
        REQUIRE(w.finish().ok());
    }
    loco::motion_clip one;
    one.skeleton = s;
    one.frame_time = 1.0 / 30;
    one.frames = row;
    CHECK(slurp(target) == loco::write_bvh(one));
    CHECK(no_partial_for(target));
    // A folder that does not exist: the open fails with the path.
    loco::bvh_stream_writer w;
    auto r = w.open(motion_output_tmp() + "/no/such/folder/x.bvh", s, 1, 1.0 / 30);
    REQUIRE_FALSE(r.ok());
    CHECK(r.err().code == loco::error_code::io_error);
    CHECK(r.err().file == motion_output_tmp() + "/no/such/folder/x.bvh");
}

TEST_CASE("output_file: two writers of one target get distinct temporaries; the last commit wins") {
    const std::string target = motion_output_tmp() + "/twice.txt";
    loco::output_file a, b;
    REQUIRE(a.open(target).ok());
    REQUIRE(b.open(target).ok());
    CHECK(exists(target + ".partial0"));
    CHECK(exists(target + ".partial1"));
    a.write("first");
    b.write("second");
    REQUIRE(a.commit().ok());
    CHECK(slurp(target) == "first");
    REQUIRE(b.commit().ok());
    CHECK(slurp(target) == "second");
    CHECK(no_partial_for(target));
    CHECK_FALSE(a.commit().ok());  // already committed
}
