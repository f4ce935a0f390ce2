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
    const loco_test::tool_run b = loco_test::run_tool("build -o test_cmd_offline.loco --synthetic --mirror off --emit-header test_cmd_offline_lib.hpp --namespace my_lib");
    REQUIRE(b.status == 0);
    REQUIRE(b.lines.size() == 68);
    for (const char* k : {"sample", "name", "file", "t0", "t1", "period", "v", "omega", "v_lateral", "v_forward", "backward",
                          "pattern", "fourier_rms_deg", "fourier_max_deg", "closure_rms_deg", "left_heel_strike_phase",
                          "right_toe_off_phase", "right_heel_strike_phase", "warnings"})
        CHECK_MESSAGE(has_key(b.lines[0], k), k);
    CHECK(b.lines[0].find("synthetic_straight_v0.40") != std::string::npos);
    CHECK(slurp("test_cmd_offline_lib.hpp").find("namespace my_lib") != std::string::npos);

    const loco_test::tool_run i = loco_test::run_tool("info test_cmd_offline.loco --svg test_cmd_offline.svg");
    REQUIRE(i.status == 0);
    REQUIRE(i.lines.size() == 69);
    CHECK(number(i.lines[0], "samples") == 68);
    CHECK(number(i.lines[0], "dimension") == 3);
    CHECK(number(i.lines[0], "harmonics") == 8);
    CHECK(i.lines[0].find("SYNTHETIC") != std::string::npos);
    CHECK(has_key(i.lines[1], "contacts_left"));
    CHECK(has_key(i.lines[1], "warp"));
    CHECK(i.lines[1].find("\"warp\":[[") != std::string::npos);  // registered by default: knots
    {
        const loco_test::tool_run off = loco_test::run_tool("build -o test_cmd_offline_off.loco --synthetic --mirror off --register off");
        REQUIRE(off.status == 0);
        const loco_test::tool_run io = loco_test::run_tool("info test_cmd_offline_off.loco");
        REQUIRE(io.status == 0);
        REQUIRE(io.lines.size() == 69);
        CHECK(io.lines[1].find("\"warp\":[]") != std::string::npos);
        CHECK(loco_test::run_tool("build -o x.loco --synthetic --register maybe").status != 0);
    }
    const std::string svg = slurp("test_cmd_offline.svg");
    CHECK(svg.find("<svg") == 0);
    std::size_t lines = 0;
    for (std::size_t at = svg.find("<line"); at != std::string::npos; at = svg.find("<line", at + 1)) ++lines;
    CHECK(lines >= 3 * static_cast<std::size_t>(number(i.lines[0], "edges")));  // every edge in all three views

    // A corrupt library: an error line and exit status 2.
    std::string bytes = slurp("test_cmd_offline.loco");
    bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 1);
    std::ofstream("test_cmd_offline_bad.loco", std::ios::binary) << bytes;
    const loco_test::tool_run bad = loco_test::run_tool("info test_cmd_offline_bad.loco");
    CHECK(bad.status == 2);
    REQUIRE(!bad.lines.empty());
    CHECK(bad.lines[0].find("checksum") != std::string::npos);
    CHECK(loco_test::run_tool("build --synthetic").status == 2);                  // no -o
    CHECK(loco_test::run_tool("build -o x.loco --synthetic --harmonics 2.5").status == 2);
    for (const char* f : {"test_cmd_offline.loco", "test_cmd_offline_lib.hpp", "test_cmd_offline.svg", "test_cmd_offline_bad.loco",
                          "test_cmd_offline_off.loco"})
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

namespace {

// Runs the tool with `args` and keeps what it wrote on stderr in `err` (run_tool discards it: its own redirection
// is commented out by the trailing '#').
loco_test::tool_run run_with_stderr(const std::string& args, std::string& err) {
    const std::string errfile = "test_cmd_offline_stderr.txt";
    const loco_test::tool_run r = loco_test::run_tool(args + " 2>" + errfile + " #");
    err = slurp(errfile);
    std::remove(errfile.c_str());
    return r;
}
int run_tool_stderr(const std::string& args, std::string& err, std::size_t* out_lines = nullptr) {
    const loco_test::tool_run r = run_with_stderr(args, err);
    if (out_lines) *out_lines = r.lines.size();
    return r.status;
}

bool file_exists(const std::string& p) { return std::ifstream(p).good(); }

}  // namespace

TEST_CASE("loco build: bad clips are skipped with a warning, --strict makes them errors, nothing written on failure") {
    if (loco_test::tool_path().empty()) {
        MESSAGE("SKIPPED: the loco tool is not built");
        return;
    }
    namespace off = loco::offline;
    auto good = off::synthesize_walk({1.0, 0, 0}, "good");
    REQUIRE(good.ok());
    off::walker_options shortopt;
    shortopt.cycles = 1.05;  // starts at phase 0.75: one left toe-off only, no complete cycle
    auto cut = off::synthesize_walk({1.0, 0, 0}, "short", shortopt);
    REQUIRE(cut.ok());
    off::skeleton_convention conv;
    conv.carrier = off::skeleton_convention::carrier_kind::identity;
    auto other = off::write_in_convention(good->clip, conv);
    REQUIRE(other.ok());
    REQUIRE(loco::write_bvh_file("test_cmd_offline_good.bvh", good->clip).ok());
    REQUIRE(loco::write_bvh_file("test_cmd_offline_short.bvh", cut->clip).ok());
    REQUIRE(loco::write_bvh_file("test_cmd_offline_carrier.bvh", *other).ok());
    const std::string lib = "test_cmd_offline_bad_clips.loco";
    std::remove(lib.c_str());
    std::string err;
    std::size_t rows = 0;

    // Default: the short clip is skipped, named, with the reason; the good clip's cycles are all used.
    CHECK(run_tool_stderr("build -o " + lib + " test_cmd_offline_good.bvh test_cmd_offline_short.bvh", err, &rows) == 0);
    CHECK(err.find("warning: skipped test_cmd_offline_short.bvh") != std::string::npos);
    CHECK(err.find("no complete gait cycle") != std::string::npos);
    CHECK(rows >= 2);  // --cycles all: every complete cycle of the good clip
    CHECK(file_exists(lib));
    std::size_t one_rows = 0;
    CHECK(run_tool_stderr("build -o " + lib + " --cycles one --mirror off test_cmd_offline_good.bvh", err, &one_rows) == 0);
    CHECK(one_rows == 1);
    CHECK(run_tool_stderr("build -o " + lib + " --cycles two test_cmd_offline_good.bvh", err) == 2);
    std::remove(lib.c_str());

    // --strict: an error naming the file, and no library (nor a temporary file) left behind.
    CHECK(run_tool_stderr("build -o " + lib + " --strict test_cmd_offline_good.bvh test_cmd_offline_short.bvh", err) == 1);
    CHECK(err.find("test_cmd_offline_short.bvh") != std::string::npos);
    CHECK(!file_exists(lib));
    // Only bad clips: an error even without --strict.
    CHECK(run_tool_stderr("build -o " + lib + " test_cmd_offline_short.bvh", err) == 1);
    CHECK(!file_exists(lib));

    // Different skeletons: an error naming both clips, with or without --strict; an existing library is kept as it was.
    std::ofstream(lib) << "old";
    CHECK(run_tool_stderr("build -o " + lib + " --emit-header test_cmd_offline_bad.hpp test_cmd_offline_good.bvh "
                          "test_cmd_offline_carrier.bvh", err) == 1);
    CHECK(err.find("test_cmd_offline_good.bvh") != std::string::npos);
    CHECK(err.find("test_cmd_offline_carrier.bvh") != std::string::npos);
    CHECK(slurp(lib) == "old");
    CHECK(!file_exists("test_cmd_offline_bad.hpp"));
    // The carrier clip alone builds (its pelvis is the motion root).
    CHECK(run_tool_stderr("build -o " + lib + " --strict test_cmd_offline_carrier.bvh", err) == 0);
    CHECK(slurp(lib) != "old");
    for (const char* f : {"test_cmd_offline_good.bvh", "test_cmd_offline_short.bvh", "test_cmd_offline_carrier.bvh"}) std::remove(f);
    std::remove(lib.c_str());
}

TEST_CASE("loco build on all 11 CMU-16 clips: every clip used or skipped with the reason") {
    if (loco_test::tool_path().empty()) {
        MESSAGE("SKIPPED: the loco tool is not built");
        return;
    }
    LOCO_REQUIRE_MOCAP(dir);
    const std::string d = dir + "/cmu16_retarget30";
    const char* const clips[] = {"16_11_walk_veer_left",        "16_13_walk_veer_right",      "16_15_walk",
                                 "16_17_walk_90-degree_left_turn", "16_19_walk_90-degree_right_turn", "16_21_walk",
                                 "16_23_walk_veer_left",        "16_25_walk_veer_right",      "16_27_walk_90-degree_left_turn",
                                 "16_29_walk_90-degree_right_turn", "16_33_slow_walk_stop"};
    std::string files;
    for (const char* c : clips) {
        const std::string p = d + "/" + c + ".bvh";
        if (!file_exists(p)) {
            MESSAGE("SKIPPED: " << p << " not found");
            return;
        }
        files += " '" + p + "'";
    }
    const std::string lib = "test_cmd_offline_cmu16.loco";
    std::string err;
    const loco_test::tool_run r = run_with_stderr("build -o " + lib + files, err);
    REQUIRE(r.status == 0);
    std::size_t from_33 = 0;
    for (const auto& line : r.lines)
        if (line.find("16_33") != std::string::npos) ++from_33;
    const bool skipped_33 = err.find("skipped") != std::string::npos && err.find("16_33") != std::string::npos;
    MESSAGE("CMU-16: " << r.lines.size() << " samples, " << from_33 << " from 16_33; stderr: " << err);
    CHECK(r.lines.size() > 11);  // every complete cycle of every clip
    CHECK((from_33 == 1) != skipped_33);
    for (const char* c : clips) {
        if (std::string(c) == "16_33_slow_walk_stop") continue;
        bool found = false;
        for (const auto& line : r.lines) found = found || line.find(c) != std::string::npos;
        CHECK_MESSAGE(found, c);
    }
    std::remove(lib.c_str());
}
