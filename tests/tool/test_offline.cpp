// The `loco analyze`, `loco build`, `loco info` commands end to end (their output formats are a contract).
#include <loco/io/bvh.hpp>
#include <loco/offline/synthetic_walker.hpp>

#include "support/test_support.hpp"

#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <sys/wait.h>
#include <vector>

namespace {

bool has_key(const std::string& json, const char* key) { return json.find(std::string("\"") + key + "\":") != std::string::npos; }

// The number after "key": in a one-line JSON object.
double number(const std::string& json, const char* key) {
    const auto k = json.find(std::string("\"") + key + "\":");
    REQUIRE(k != std::string::npos);
    return std::strtod(json.c_str() + k + std::string(key).size() + 3, nullptr);
}

std::string slurp(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace

TEST_CASE("loco build --synthetic, loco info (with the SVG), --emit-header") {
    if (loco_test::tool_path().empty()) {
        MESSAGE("SKIPPED: the loco tool is not built");
        return;
    }
    const loco_test::tool_run b = loco_test::run_tool("build -o test_cmd_offline.lib --synthetic --mirror off --emit-header test_cmd_offline_lib.hpp --namespace my_lib");
    REQUIRE(b.status == 0);
    REQUIRE(b.lines.size() == 68);
    for (const char* k : {"sample", "name", "file", "t0", "t1", "period", "v", "omega", "v_lateral", "v_forward", "backward",
                          "pattern", "fourier_rms_deg", "fourier_max_deg", "closure_rms_deg", "warnings"})
        CHECK_MESSAGE(has_key(b.lines[0], k), k);
    CHECK(b.lines[0].find("synthetic_straight_v0.40") != std::string::npos);
    CHECK(slurp("test_cmd_offline_lib.hpp").find("namespace my_lib") != std::string::npos);

    const loco_test::tool_run i = loco_test::run_tool("info test_cmd_offline.lib --svg test_cmd_offline.svg");
    REQUIRE(i.status == 0);
    REQUIRE(i.lines.size() == 69);
    CHECK(number(i.lines[0], "samples") == 68);
    CHECK(number(i.lines[0], "dimension") == 3);
    CHECK(number(i.lines[0], "harmonics") == 8);
    CHECK(i.lines[0].find("SYNTHETIC") != std::string::npos);
    CHECK(has_key(i.lines[1], "contacts_left"));
    const std::string svg = slurp("test_cmd_offline.svg");
    CHECK(svg.find("<svg") == 0);
    std::size_t lines = 0;
    for (std::size_t at = svg.find("<line"); at != std::string::npos; at = svg.find("<line", at + 1)) ++lines;
    CHECK(lines >= 3 * static_cast<std::size_t>(number(i.lines[0], "edges")));  // every edge in all three views

    // A corrupt library: an error line and exit status 2.
    std::string bytes = slurp("test_cmd_offline.lib");
    bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 1);
    std::ofstream("test_cmd_offline_bad.lib", std::ios::binary) << bytes;
    const loco_test::tool_run bad = loco_test::run_tool("info test_cmd_offline_bad.lib");
    CHECK(bad.status == 2);
    REQUIRE(!bad.lines.empty());
    CHECK(bad.lines[0].find("checksum") != std::string::npos);
    CHECK(loco_test::run_tool("build --synthetic").status == 2);                  // no -o
    CHECK(loco_test::run_tool("build -o x.lib --synthetic --harmonics 2.5").status == 2);
    for (const char* f : {"test_cmd_offline.lib", "test_cmd_offline_lib.hpp", "test_cmd_offline.svg", "test_cmd_offline_bad.lib"})
        std::remove(f);
}

TEST_CASE("loco analyze on a synthetic clip written as BVH") {
    if (loco_test::tool_path().empty()) {
        MESSAGE("SKIPPED: the loco tool is not built");
        return;
    }
    auto c = loco::offline::synthesize_walk({0.9, 0.4, 0.15}, "cmd");
    REQUIRE(c.ok());
    REQUIRE(loco::write_bvh_file("test_cmd_offline.bvh", c->clip).ok());
    const loco_test::tool_run a = loco_test::run_tool("analyze test_cmd_offline.bvh");
    REQUIRE(a.status == 0);
    REQUIRE(a.lines.size() == 1);
    for (const char* k : {"file", "t0", "t1", "period", "v", "omega", "v_lateral", "v_forward", "pattern", "radius", "backward",
                          "left_toe_off", "right_toe_off", "warnings", "cycle", "cycles", "selected", "reason"})
        CHECK_MESSAGE(has_key(a.lines[0], k), k);
    CHECK(number(a.lines[0], "omega") == doctest::Approx(0.4).epsilon(0.02));
    CHECK(number(a.lines[0], "v_lateral") == doctest::Approx(0.15).epsilon(0.1));
    CHECK(number(a.lines[0], "period") == doctest::Approx(c->period).epsilon(0.01));
    CHECK(a.lines[0].find("\"pattern\":\"arc\"") != std::string::npos);
    const loco_test::tool_run all = loco_test::run_tool("analyze --all-cycles test_cmd_offline.bvh");
    CHECK(all.lines.size() >= 2);
    const loco_test::tool_run missing = loco_test::run_tool("analyze test_cmd_offline.bvh /nonexistent/clip.bvh");
    CHECK(missing.status == 2);
    REQUIRE(missing.lines.size() == 2);
    CHECK(has_key(missing.lines[1], "error"));
    CHECK(loco_test::run_tool("analyze --t0 1").status == 2);
    std::remove("test_cmd_offline.bvh");
}
