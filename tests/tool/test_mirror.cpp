// `loco build --mirror on|off --mirror-map FILE` end to end: each clip's left/right mirror is a sample of its own.
#include <loco/io/bvh.hpp>
#include <loco/offline/synthetic_walker.hpp>

#include "support/test_support.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <string>

namespace {

double mirror_tool_number(const std::string& json, const char* key) {
    const auto k = json.find(std::string("\"") + key + "\":");
    REQUIRE(k != std::string::npos);
    return std::strtod(json.c_str() + k + std::string(key).size() + 3, nullptr);
}

std::string mirror_tool_name(const std::string& json) {
    const std::string key = "\"name\":\"";
    const auto k = json.find(key);
    REQUIRE(k != std::string::npos);
    return json.substr(k + key.size(), json.find('"', k + key.size()) - k - key.size());
}

}  // namespace

TEST_CASE("loco build mirrors every clip by default (--mirror on|off, --mirror-map)") {
    if (loco_test::tool_path().empty()) {
        MESSAGE("SKIPPED: the loco tool is not built");
        return;
    }
    // The synthetic set: 68 clips and their 68 mirrors; a curve's mirror is the opposite curve.
    const loco_test::tool_run syn = loco_test::run_tool("build -o test_tool_mirror_syn.loco --synthetic");
    REQUIRE(syn.status == 0);
    REQUIRE(syn.lines.size() == 136);
    std::map<std::string, std::string> rows;
    for (const auto& l : syn.lines) rows[mirror_tool_name(l)] = l;
    for (const auto& r : rows)
        if (r.first.find(" (mirror)") == std::string::npos) CHECK_MESSAGE(rows.count(r.first + " (mirror)") == 1, r.first);
    const std::string& left = rows["synthetic_curve_left_drift_right_v1.10"];
    const std::string& mirrored = rows["synthetic_curve_left_drift_right_v1.10 (mirror)"];
    REQUIRE(!mirrored.empty());
    CHECK(mirror_tool_number(mirrored, "omega") == doctest::Approx(-mirror_tool_number(left, "omega")).epsilon(0.02));
    CHECK(mirror_tool_number(mirrored, "v_lateral") == doctest::Approx(-mirror_tool_number(left, "v_lateral")).epsilon(0.02));
    CHECK(mirror_tool_number(mirrored, "v") == doctest::Approx(mirror_tool_number(left, "v")).epsilon(0.02));

    // A BVH clip: the clip, then its mirror; --mirror off gives the clip only.
    auto c = loco::offline::synthesize_walk({1.0, 0.5, 0.0}, "curve");
    REQUIRE(c.ok());
    REQUIRE(loco::write_bvh_file("test_tool_mirror.bvh", c->clip).ok());
    const loco_test::tool_run on = loco_test::run_tool("build -o test_tool_mirror.loco --cycles one test_tool_mirror.bvh");
    REQUIRE(on.status == 0);
    REQUIRE(on.lines.size() == 2);
    CHECK(mirror_tool_name(on.lines[0]) == "test_tool_mirror.bvh");
    CHECK(mirror_tool_name(on.lines[1]) == "test_tool_mirror.bvh (mirror)");
    CHECK(mirror_tool_number(on.lines[0], "omega") == doctest::Approx(0.5).epsilon(0.02));
    CHECK(mirror_tool_number(on.lines[1], "omega") == doctest::Approx(-0.5).epsilon(0.02));
    const loco_test::tool_run off = loco_test::run_tool("build -o test_tool_mirror.loco --cycles one --mirror off test_tool_mirror.bvh");
    REQUIRE(off.status == 0);
    CHECK(off.lines.size() == 1);
    CHECK(loco_test::run_tool("build -o test_tool_mirror.loco --mirror maybe test_tool_mirror.bvh").status == 2);

    // A pair file: pairs the names already say are accepted; a malformed one is a usage error.
    std::ofstream("test_tool_mirror_pairs.txt") << "# left right\nLeftHand RightHand\n";
    CHECK(loco_test::run_tool("build -o test_tool_mirror.loco --cycles one --mirror-map test_tool_mirror_pairs.txt test_tool_mirror.bvh").lines.size() == 2);
    std::ofstream("test_tool_mirror_pairs.txt") << "LeftHand\n";
    CHECK(loco_test::run_tool("build -o test_tool_mirror.loco --mirror-map test_tool_mirror_pairs.txt test_tool_mirror.bvh").status == 2);

    // A skeleton that is not left/right symmetric cannot be mirrored.
    loco::motion_clip asym = c->clip;
    const int r = asym.skeleton.find_joint("RightUpLeg");
    asym.skeleton.set_offset(r, asym.skeleton.offset(r) + Eigen::Vector3d(0, 0.1, 0));
    REQUIRE(loco::write_bvh_file("test_tool_mirror_asym.bvh", asym).ok());
    // An error with --strict; else the clip alone, with a warning.
    CHECK(loco_test::run_tool("build -o test_tool_mirror.loco --strict test_tool_mirror_asym.bvh").status == 1);
    const loco_test::tool_run asym_run = loco_test::run_tool("build -o test_tool_mirror.loco --cycles one test_tool_mirror_asym.bvh");
    CHECK(asym_run.status == 0);
    CHECK(asym_run.lines.size() == 1);
    CHECK(loco_test::run_tool("build -o test_tool_mirror.loco --mirror off test_tool_mirror_asym.bvh").status == 0);
    for (const char* f : {"test_tool_mirror_syn.loco", "test_tool_mirror.loco", "test_tool_mirror.bvh", "test_tool_mirror_pairs.txt",
                          "test_tool_mirror_asym.bvh"})
        std::remove(f);
}
