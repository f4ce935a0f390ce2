// The hostile-file corpus in tests/data/bad_bvh: every reject_*.bvh fails with the exact line, column and reason
// listed here (checked by hand against the file), every accept_*.bvh parses to the structure listed. Every file in
// the folder must be listed, so a new case cannot be added without its expectation.
#include <loco/io/bvh.hpp>
#include <loco/skeleton/kinematics.hpp>

#include <support/test_support.hpp>

#include <dirent.h>

#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <new>
#include <set>
#include <string>
#include <vector>

#include "support/alloc_counter.hpp"  // counting global operator new (this file is its own executable)

namespace {

struct reject_case {
    const char* file;
    int line;
    int column;
    const char* reason;  // substring of the message
};

// line:column is where the offending token starts (or where the input ended for truncations).
const reject_case k_rejects[] = {
    {"reject_brace_in_name.bvh", 2, 11, "joint name 'Hip: {' contains '{' or '}'"},
    {"reject_channel_count_short.bvh", 10, 5, "CHANNELS 4 of joint 'Leg' lists only 3 channel names"},
    {"reject_channel_count_too_big.bvh", 9, 14, "channel count '7' is not an integer in 0..6"},
    {"reject_channel_twice.bvh", 9, 36, "channel 'Zrotation' listed twice"},
    {"reject_deep_nesting.bvh", 1026, 1, "nested deeper than 256"},
    {"reject_duplicate_joint.bvh", 6, 9, "duplicate joint name 'Hips'"},
    {"reject_empty.bvh", 1, 1, "expected 'HIERARCHY'"},
    {"reject_frame_count_larger_than_data.bvh", 21, 1, "truncated motion data"},
    {"reject_frame_count_negative.bvh", 17, 9, "frame count '-2' is not a non-negative integer"},
    {"reject_frame_count_not_integer.bvh", 17, 9, "frame count '2.5' is not a non-negative integer"},
    {"reject_frame_count_smaller_than_data.bvh", 20, 1, "more frame lines than 'Frames: 1'"},
    {"reject_frame_time_nan.bvh", 18, 13, "frame time is not finite"},
    {"reject_frame_time_negative.bvh", 18, 13, "frame time must be > 0"},
    {"reject_frame_time_non_numeric.bvh", 18, 13, "frame time 'fast' is not a number"},
    {"reject_frame_time_zero.bvh", 18, 13, "frame time must be > 0"},
    {"reject_inf_value.bvh", 19, 14, "non-finite value '-inf' in frame 1"},
    {"reject_junk_in_joint.bvh", 10, 5, "unexpected 'Endsite' in joint 'Leg'"},
    {"reject_malformed_number.bvh", 20, 8, "non-numeric value '1.2.3' in frame 2"},
    {"reject_missing_hierarchy.bvh", 1, 1, "expected 'HIERARCHY'"},
    {"reject_missing_offset.bvh", 6, 9, "joint 'Leg' has no OFFSET"},
    {"reject_nan_value.bvh", 20, 12, "non-finite value 'nan' in frame 2"},
    {"reject_no_channels.bvh", 10, 1, "declares no channels"},
    {"reject_no_motion.bvh", 16, 1, "truncated hierarchy: expected 'MOTION'"},
    {"reject_non_numeric_value.bvh", 20, 10, "non-numeric value 'x1' in frame 2"},
    {"reject_offset_after_child.bvh", 14, 5, "OFFSET after a child of joint 'Leg'"},
    {"reject_offset_non_numeric.bvh", 8, 14, "OFFSET value '-4O' is not a number"},
    {"reject_out_of_range_value.bvh", 20, 17, "'1e400' is out of range"},
    {"reject_text_after_frame_time.bvh", 18, 18, "unexpected text after the frame time"},
    {"reject_too_few_values.bvh", 20, 19, "too few values on frame line 2: 8 of 9"},
    {"reject_too_many_values.bvh", 20, 23, "too many values on frame line 2: expected 9"},
    {"reject_truncated_frame_line.bvh", 20, 9, "too few values on frame line 2: 4 of 9"},
    {"reject_truncated_hierarchy.bvh", 10, 1, "truncated hierarchy: '}' expected to close joint 'Leg'"},
    {"reject_truncated_motion.bvh", 21, 1, "truncated motion data: 'Frames: 3' declared, 2 frame lines found"},
    {"reject_unclosed_end_site.bvh", 13, 1, "'}' expected to close End Site"},
    {"reject_unknown_channel.bvh", 9, 26, "unknown channel 'Wrotation'"},
    // Names (the rule at the top of io/bvh.hpp): the column is the offending byte's, the message shows it as \xNN.
    {"reject_nul_in_joint_name.bvh", 6, 13, "joint name 'Left\\x00Leg' contains the control byte 0x00"},
    {"reject_control_byte_in_name.bvh", 6, 13, "joint name 'Left\\x1B[31mLeg' contains the control byte 0x1B"},
    {"reject_tab_inside_name.bvh", 6, 13, "joint name 'Left\\x09Leg' contains the control byte 0x09"},
    {"reject_name_not_utf8.bvh", 6, 10, "joint name 'H\\xE9ft' is not valid UTF-8 (byte 0xE9)"},
    {"reject_name_overlong_utf8.bvh", 6, 12, "joint name 'Leg\\xC0\\xAFx' is not valid UTF-8 (byte 0xC0)"},
    {"reject_name_utf8_surrogate.bvh", 6, 12, "joint name 'Leg\\xED\\xA0\\x80' is not valid UTF-8 (byte 0xED)"},
    {"reject_name_truncated_utf8.bvh", 6, 12, "joint name 'Leg\\xE2\\x82' is not valid UTF-8 (byte 0xE2)"},
    {"reject_nul_in_channel_name.bvh", 9, 26, "unknown channel 'Yrot\\x00tion'"},
};

struct accept_case {
    const char* file;
    int joints;
    int dofs;
    int frames;
};

const accept_case k_accepts[] = {
    {"accept_blank_lines_and_trailing_space.bvh", 2, 9, 2},
    {"accept_brace_on_joint_line.bvh", 2, 9, 1},
    {"accept_crlf_tabs_bom.bvh", 2, 9, 2},
    {"accept_multiple_roots.bvh", 3, 12, 1},
    {"accept_name_with_spaces.bvh", 2, 9, 1},
    {"accept_position_channels_everywhere.bvh", 2, 12, 1},
    {"accept_scientific_notation.bvh", 2, 9, 2},
    {"accept_utf8_name.bvh", 2, 9, 1},
    {"accept_zero_frames.bvh", 2, 9, 0},
};

std::string corpus_dir() { return loco_test::data_dir() + "/bad_bvh"; }

std::vector<std::string> list_corpus() {
    std::vector<std::string> names;
    if (DIR* d = ::opendir(corpus_dir().c_str())) {
        while (dirent* e = ::readdir(d)) {
            const std::string n = e->d_name;
            if (n.size() > 4 && n.substr(n.size() - 4) == ".bvh") names.push_back(n);
        }
        ::closedir(d);
    }
    return names;
}

}  // namespace

TEST_CASE("bad_bvh corpus: every file is listed here, with at least 20 rejects") {
    std::set<std::string> listed;
    for (const auto& c : k_rejects) listed.insert(c.file);
    for (const auto& c : k_accepts) listed.insert(c.file);
    const auto files = list_corpus();
    CHECK(files.size() == listed.size());
    for (const auto& f : files) CHECK_MESSAGE(listed.count(f) == 1, f);
    CHECK(sizeof(k_rejects) / sizeof(k_rejects[0]) >= 20);
}

TEST_CASE("bad_bvh corpus: each reject fails with the exact line, column and reason") {
    for (const auto& c : k_rejects) {
        const std::string path = corpus_dir() + "/" + c.file;
        CAPTURE(path);
        auto r = loco::read_bvh_file(path);
        REQUIRE_FALSE(r.ok());
        const loco::error& e = r.err();
        CHECK(e.code == loco::error_code::parse_error);
        CHECK(e.file == path);
        CHECK(e.line == c.line);
        CHECK(e.column == c.column);
        CHECK_MESSAGE(e.message.find(c.reason) != std::string::npos, e.message);
        // The formatted error names the line (what `loco bvh-info` prints).
        CHECK(e.to_string().find(":" + std::to_string(c.line) + ":") != std::string::npos);
    }
}

TEST_CASE("bad_bvh corpus: each accepted oddity parses, and its values are right") {
    for (const auto& c : k_accepts) {
        const std::string path = corpus_dir() + "/" + c.file;
        CAPTURE(path);
        auto r = loco::read_bvh_file(path);
        REQUIRE_MESSAGE(r.ok(), r.err().to_string());
        CHECK(r->skeleton.joint_count() == c.joints);
        CHECK(r->skeleton.dof_count() == c.dofs);
        CHECK(static_cast<int>(r->frame_count()) == c.frames);
    }
    const double deg = 3.14159265358979323846 / 180;
    auto sci = loco::read_bvh_file(corpus_dir() + "/accept_scientific_notation.bvh");
    REQUIRE(sci.ok());
    CHECK(sci->frame_time == 3.3333e-2);
    const double want[9] = {1, 90, 2, 0, 0, 2.29867e-17, 10, 20, 30};
    for (int d = 0; d < 9; ++d) {
        const double scale = d < 3 ? sci->skeleton.unit_scale() : deg;
        CHECK(sci->value(0, d) == doctest::Approx(want[d] * scale).epsilon(1e-12));
    }
    auto names = loco::read_bvh_file(corpus_dir() + "/accept_name_with_spaces.bvh");
    REQUIRE(names.ok());
    CHECK(names->skeleton.find_joint("Left Leg (upper)") == 1);
    // UTF-8 names (2-, 3- and 4-byte sequences) are kept byte for byte and written back as they came.
    const std::string utf8_name = "H\xC3\xBC" "fte \xE5\xB7\xA6\xE8\x84\x9A \xF0\x9F\xA6\xB5";
    auto utf8 = loco::read_bvh_file(corpus_dir() + "/accept_utf8_name.bvh");
    REQUIRE(utf8.ok());
    CHECK(utf8->skeleton.name(1) == utf8_name);
    auto utf8_again = loco::read_bvh(loco::write_bvh(*utf8));
    REQUIRE_MESSAGE(utf8_again.ok(), utf8_again.err().to_string());
    CHECK(utf8_again->skeleton.name(1) == utf8_name);
    auto crlf = loco::read_bvh_file(corpus_dir() + "/accept_crlf_tabs_bom.bvh");
    REQUIRE(crlf.ok());
    CHECK(crlf->skeleton.name(0) == "Hips");
    CHECK(crlf->frame_time == 0.0083333);
    auto roots = loco::read_bvh_file(corpus_dir() + "/accept_multiple_roots.bvh");
    REQUIRE(roots.ok());
    CHECK(roots->skeleton.parent(2) == -1);
    CHECK(roots->skeleton.name(2) == "Prop");
    // Position channels equal to the offset: FK bone length stays 40 cm (replaced, not doubled).
    auto pos = loco::read_bvh_file(corpus_dir() + "/accept_position_channels_everywhere.bvh");
    REQUIRE(pos.ok());
    std::vector<Eigen::Isometry3d> w(2);
    REQUIRE(loco::forward_kinematics<double>(pos->skeleton, pos->frame(0), loco::span<Eigen::Isometry3d>(w)));
    CHECK((w[1].translation() - w[0].translation()).norm() == doctest::Approx(40 * pos->skeleton.unit_scale()));
}

TEST_CASE("bvh: every single byte inside a joint name, against the name rule") {
    // "JOINT Le?g" with each byte value: printable ASCII (braces aside) is accepted and kept, control bytes and
    // lone bytes >= 0x80 (never valid UTF-8 alone) are rejected at the byte's column (13) on line 6.
    auto text = loco::read_text_file(corpus_dir() + "/accept_name_with_spaces.bvh");
    REQUIRE(text.ok());
    const std::string joint_line = "JOINT Left Leg (upper)";
    const std::size_t at = text->find(joint_line);
    REQUIRE(at != std::string::npos);
    int accepted = 0, rejected = 0;
    for (int b = 0; b < 256; ++b) {
        if (b == '\n') continue;  // ends the line: a different file
        const std::string name = std::string("Left") + static_cast<char>(b) + "Leg";
        std::string t = *text;
        t.replace(at, joint_line.size(), "JOINT " + name);
        CAPTURE(b);
        auto r = loco::read_bvh(t);
        const bool want = b >= 0x20 && b < 0x7F && b != '{' && b != '}';
        REQUIRE(r.ok() == want);
        if (want) {
            CHECK(r->skeleton.name(1) == name);
            ++accepted;
        } else {
            CHECK(r.err().line == 6);
            CHECK(r.err().column == 13);
            // The message is printable: no control byte, no byte >= 0x80 (the bad byte is spelled \xNN).
            for (char c : r.err().message) CHECK((static_cast<unsigned char>(c) >= 0x20 && static_cast<unsigned char>(c) < 0x7F));
            ++rejected;
        }
    }
    CHECK(accepted == 0x7F - 0x20 - 2);
    CHECK(rejected == 255 - accepted);
}

TEST_CASE("bvh: max_depth option and deep nesting without recursion") {
    auto text = loco::read_text_file(corpus_dir() + "/reject_deep_nesting.bvh");
    REQUIRE(text.ok());
    loco::bvh_read_options opt;
    opt.max_depth = 300;
    auto r = loco::read_bvh(*text, opt);
    REQUIRE_MESSAGE(r.ok(), r.err().to_string());
    CHECK(r->skeleton.joint_count() == 300);
    CHECK(r->skeleton.parent(299) == 298);
    opt.max_depth = 10;
    auto r2 = loco::read_bvh(*text, opt);
    REQUIRE_FALSE(r2.ok());
    CHECK(r2.err().line == 2 + 4 * 10);
    // 100000 nested joints: an explicit stack, so no stack overflow (and the error names the limit).
    std::string deep = "HIERARCHY\n";
    for (int i = 0; i < 100000; ++i) deep += (i ? "JOINT j" : "ROOT j") + std::to_string(i) + "\n{\nOFFSET 0 1 0\n";
    opt.max_depth = 256;
    auto r3 = loco::read_bvh(deep, opt);
    REQUIRE_FALSE(r3.ok());
    CHECK(r3.err().message.find("nested deeper than 256") != std::string::npos);
}

TEST_CASE("bvh: a huge declared frame count does not allocate on the header's word") {
    // 'Frames: 10^14' with two lines: must fail as truncated, without reserving 10^14 * 9 doubles.
    loco_test::reset_largest_allocation();
    auto r = loco::read_bvh_file(corpus_dir() + "/reject_frame_count_larger_than_data.bvh");
    CHECK(loco_test::largest_allocation() < (1u << 20));
    REQUIRE_FALSE(r.ok());
    // The probe works: a 2 MiB request is seen.
    loco_test::reset_largest_allocation();
    std::vector<char> probe(2u << 20, 'x');
    CHECK(loco_test::largest_allocation() >= (2u << 20));
    CHECK(probe.back() == 'x');
    CHECK(r.err().message.find("truncated motion data") != std::string::npos);
}

TEST_CASE("bvh: i/o errors") {
    auto r = loco::read_bvh_file(corpus_dir() + "/does_not_exist.bvh");
    REQUIRE_FALSE(r.ok());
    CHECK(r.err().code == loco::error_code::io_error);
}
