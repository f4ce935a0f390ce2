// `loco bvh-info`: one JSON object per line per file, the documented keys, errors with the line number, exit status.
#include <support/test_support.hpp>

#include <sys/wait.h>

#include <cstdio>
#include <string>
#include <vector>

namespace {

bool has(const std::string& s, const std::string& what) { return s.find(what) != std::string::npos; }

}  // namespace

TEST_CASE("loco bvh-info: good and bad files") {
    if (loco_test::tool_path().empty()) {
        MESSAGE("SKIPPED: loco tool not built");
        return;
    }
    const std::string d = loco_test::data_dir() + "/bad_bvh/";
    const auto ok = loco_test::run_tool("bvh-info '" + d + "accept_multiple_roots.bvh' '" + d + "accept_crlf_tabs_bom.bvh'");
    CHECK(ok.status == 0);
    REQUIRE(ok.lines.size() == 2);
    for (const char* key : {"\"file\":", "\"joints\":3", "\"dofs\":12", "\"frames\":1", "\"frame_time\":0.04",
                            "\"channel_orders\":[\"ZYX\"]", "\"semantic\":{\"pelvis\":\"Hips\"}", "\"units\":\"cm\"",
                            "\"height_m\":"})
        CHECK_MESSAGE(has(ok.lines[0], key), key << " in " << ok.lines[0]);
    CHECK(has(ok.lines[1], "\"frame_time\":0.0083333"));
    CHECK(ok.lines[0].front() == '{');
    CHECK(ok.lines[0].back() == '}');

    const auto bad = loco_test::run_tool("bvh-info '" + d + "accept_zero_frames.bvh' '" + d + "reject_nan_value.bvh'");
    CHECK(bad.status == 2);
    REQUIRE(bad.lines.size() == 2);
    CHECK(has(bad.lines[0], "\"frames\":0"));
    CHECK(has(bad.lines[1], "\"error\":"));
    CHECK(has(bad.lines[1], "reject_nan_value.bvh:20:12: non-finite value"));

    const auto usage = loco_test::run_tool("bvh-info --units furlongs '" + d + "accept_zero_frames.bvh'");
    CHECK(usage.status == 2);
    CHECK(usage.lines.empty());
    const auto none = loco_test::run_tool("bvh-info ");
    CHECK(none.status == 2);
}

TEST_CASE("loco bvh-info: real clips") {
    if (loco_test::tool_path().empty()) return;
    LOCO_REQUIRE_MOCAP(dir);
    const auto r = loco_test::run_tool("bvh-info --tpose detect '" + dir + "/cmu_cgspeed/07_01.bvh' '" + dir +
                            "/bandai/dataset-2_walk_normal_001.bvh'");
    CHECK(r.status == 0);
    REQUIRE(r.lines.size() == 2);
    CHECK(has(r.lines[0], "\"joints\":31"));
    CHECK(has(r.lines[0], "\"frames\":316"));
    CHECK(has(r.lines[0], "\"units\":\"cmu\""));
    CHECK(has(r.lines[0], "\"tpose_dropped\":true"));
    CHECK(has(r.lines[0], "\"left_toe_tip\":\"LeftToeBase/End Site\""));
    CHECK(has(r.lines[1], "\"joints\":22"));
    CHECK(has(r.lines[1], "\"channel_orders\":[\"ZXY\"]"));
    CHECK(has(r.lines[1], "\"left_shoulder\":\"UpperArm_L\""));
}
