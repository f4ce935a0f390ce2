// `loco quality` end to end on the built-in synthetic library, with raw clips made by `loco synth` (lock off: the
// baseline a locked output beats; lock on: the baseline an unlocked output misses): the tables go to stdout and no
// file is written unless --table says where; --check exits 1 exactly when a rule fails; --loo prints leave-one-out
// fidelity (each sample left out with its mirror); bad usage exits 2.
#include "support/temp_dir.hpp"
#include "support/test_support.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <dirent.h>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

namespace {

std::string quality_tmp() {
    static const std::string dir = loco_test::make_temp_dir("tool_quality");
    return dir;
}

// Runs the tool inside `dir` (the current folder of the run); stdout captured, stderr discarded.
loco_test::tool_run quality_run_in(const std::string& dir, const std::string& args) {
    return loco_test::run_tool(args, dir);
}

std::vector<std::string> quality_dir_entries(const std::string& dir) {
    std::vector<std::string> out;
    if (DIR* d = opendir(dir.c_str())) {
        while (const dirent* e = readdir(d)) {
            const std::string n = e->d_name;
            if (n != "." && n != "..") out.push_back(n);
        }
        closedir(d);
    }
    return out;
}

std::size_t quality_count(const loco_test::tool_run& r, const std::string& needle) {
    std::size_t k = 0;
    for (const auto& l : r.lines) k += l.find(needle) != std::string::npos ? 1 : 0;
    return k;
}

}  // namespace

TEST_CASE("loco quality: raw baseline beside the output, files only where asked, --check follows the rules") {
    if (loco_test::tool_path().empty()) {
        MESSAGE("SKIPPED: the loco tool is not built (LOCO_BUILD_TOOLS=OFF)");
        return;
    }
    const std::string tmp = quality_tmp();
    static bool made = false;  // doctest runs the case once per subcase: make the inputs once
    if (!made) {
        const std::string lib = tmp + "/synthetic.loco", csv = tmp + "/straight.csv";
        REQUIRE(loco_test::run_tool("build -o '" + lib + "' --synthetic").status == 0);
        {
            std::ofstream f(csv);
            f << "t,v,omega,v_lateral\n0,1.0,0,0\n";
        }
        // Raw clips: the library's own straight walk, with and without the foot lock.
        for (const char* lock : {"off", "on"})
            REQUIRE(loco_test::run_tool("synth '" + lib + "' --commands '" + csv + "' -o '" + tmp + "/raw_" + lock +
                                        ".bvh' --duration 12 --foot-lock " + lock)
                        .status == 0);
        made = true;
    }
    const std::string work = tmp + "/work";
    std::system(("rm -rf '" + work + "'").c_str());
    REQUIRE(::mkdir(work.c_str(), 0700) == 0);

    SUBCASE("tables on stdout, nothing written, --check passes against the unlocked walk") {
        const auto r = quality_run_in(work, "quality --synthetic '" + tmp + "/raw_off.bvh' --scripts straight_1.0 --check");
        CHECK(r.status == 0);
        CHECK(quality_dir_entries(work).empty());
        REQUIRE(!r.lines.empty());
        CHECK(r.lines.front() == "## Raw clips and loco's output");
        CHECK(quality_count(r, "| **raw clips (1)** |") == 1);
        CHECK(quality_count(r, "| **target** |") == 1);
        CHECK(quality_count(r, "| straight_1.0 (lock on) |") == 1);
        CHECK(quality_count(r, "| yes |") == 1);
        CHECK(quality_count(r, "\"measure\"") == 0);
    }
    SUBCASE("--check fails when a rule fails: an unlocked walk against the locked one skates more") {
        const auto r = quality_run_in(work, "quality --synthetic '" + tmp + "/raw_on.bvh' --scripts straight_1.0 --foot-lock off --check");
        CHECK(r.status == 1);
        CHECK(quality_count(r, "NO: skating") == 1);
        // Without --check the same run succeeds.
        CHECK(quality_run_in(work, "quality --synthetic '" + tmp + "/raw_on.bvh' --scripts straight_1.0 --foot-lock off").status == 0);
        CHECK(quality_dir_entries(work).empty());
    }
    SUBCASE("--table writes the tables there and prints JSON lines; --json prints them alone") {
        const auto r = quality_run_in(work, "quality --synthetic '" + tmp + "/raw_off.bvh' --scripts straight_1.0,corridor --table t.md");
        CHECK(r.status == 0);
        CHECK(quality_dir_entries(work) == std::vector<std::string>{"t.md"});
        CHECK(quality_count(r, "{\"measure\":\"baseline\",\"clips\":1,") == 1);
        CHECK(quality_count(r, "{\"measure\":\"targets\",") == 1);
        CHECK(quality_count(r, "\"kind\":\"raw\"") == 1);
        CHECK(quality_count(r, "\"kind\":\"output\"") == 3);  // straight, corridor A and B
        CHECK(quality_count(r, "\"script\":\"corridor\",\"agent\":\"A\"") == 1);
        CHECK(quality_count(r, "\"tracked_cycles\":") == 1);  // the corridor's agents follow paths: no script
        std::ifstream f(work + "/t.md");
        std::stringstream ss;
        ss << f.rdbuf();
        CHECK(ss.str().find("| corridor B (lock on) |") != std::string::npos);
        std::remove((work + "/t.md").c_str());
        const auto j = quality_run_in(work, "quality --synthetic '" + tmp + "/raw_off.bvh' --scripts straight_1.0 --json");
        CHECK(j.status == 0);
        CHECK(j.lines.size() == 4);
        CHECK(quality_count(j, "{\"measure\":") == 4);
        CHECK(quality_dir_entries(work).empty());
    }
    SUBCASE("--loo: each sample left out with its clip's mirror, one JSON line per sample") {
        const auto r = quality_run_in(work, "quality '" + tmp + "/synthetic.loco' --scripts straight_1.0 --loo --json");
        CHECK(r.status == 0);
        REQUIRE(quality_count(r, "{\"measure\":\"leave_one_out\",") == 1);
        std::size_t samples = 0, inside = 0;
        double error = -1, baseline = -1;
        for (const auto& l : r.lines)
            if (l.rfind("{\"measure\":\"leave_one_out\",", 0) == 0) {
                samples = std::strtoul(l.c_str() + l.find("\"samples\":") + 10, nullptr, 10);
                inside = std::strtoul(l.c_str() + l.find("\"inside\":") + 9, nullptr, 10);
                error = std::strtod(l.c_str() + l.find("\"error_cm\":") + 11, nullptr);
                baseline = std::strtod(l.c_str() + l.find("\"baseline_cm\":") + 14, nullptr);
            }
        // `build --synthetic` keeps one cycle per clip and adds each clip's mirror: every sample goes with one other.
        CHECK(samples > 100);
        CHECK(quality_count(r, "{\"measure\":\"leave_one_out_sample\",") == samples);
        CHECK(quality_count(r, "\"left_out\":2,") == samples);
        CHECK(quality_count(r, "\"name\":\"synthetic_straight_v1.00 (mirror)\",\"clip\":\"synthetic_straight_v1.00\",") == 1);
        CHECK(quality_count(r, "\"inside\":true,") == inside);
        CHECK(quality_count(r, "\"blend\":[") == inside);
        CHECK(inside > samples / 2);
        CHECK(error > 0);
        CHECK(error < baseline);
        const auto t = quality_run_in(work, "quality '" + tmp + "/synthetic.loco' --scripts straight_1.0 --loo");
        CHECK(t.status == 0);
        CHECK(quality_count(t, "| samples | inside the others' hull | blend error cm | nearest sample cm | improvement |") == 1);
        CHECK(quality_dir_entries(work).empty());
    }
    SUBCASE("clips alone: the baseline only") {
        const auto r = quality_run_in(work, "quality '" + tmp + "/raw_off.bvh' '" + tmp + "/raw_on.bvh' --per-clip");
        CHECK(r.status == 0);
        CHECK(quality_count(r, "| **raw clips (2)** |") == 1);
        CHECK(quality_count(r, "| raw: ") == 2);
        CHECK(quality_count(r, "(lock ") == 0);
    }
    std::system(("rm -rf '" + work + "'").c_str());
}

TEST_CASE("loco quality: usage errors exit 2") {
    if (loco_test::tool_path().empty()) return;
    CHECK(loco_test::run_tool("quality").status == 2);
    CHECK(loco_test::run_tool("quality --synthetic --scripts nothing").status == 2);
    CHECK(loco_test::run_tool("quality --synthetic --scripts backward_1.0").status == 2);  // no backward samples
    CHECK(loco_test::run_tool("quality /nonexistent/library.loco").status == 2);
    CHECK(loco_test::run_tool("quality /nonexistent/clip.bvh").status == 2);
    CHECK(loco_test::run_tool("quality --synthetic --fps 1").status == 2);
    CHECK(loco_test::run_tool("quality --synthetic --foot-lock maybe").status == 2);
    CHECK(loco_test::run_tool("quality a.loco b.loco").status == 2);
}

TEST_CASE("loco quality --svg DIR: one drawing per script, the corridor with both agents and its walls") {
    if (loco_test::tool_path().empty()) {
        MESSAGE("SKIPPED: the loco tool is not built (LOCO_BUILD_TOOLS=OFF)");
        return;
    }
    const std::string dir = loco_test::make_temp_dir("tool_quality_svg");
    const auto r = quality_run_in(dir, "quality --synthetic --scripts straight_1.0,corridor --svg .");
    REQUIRE(r.status == 0);
    auto names = quality_dir_entries(dir);
    std::sort(names.begin(), names.end());
    REQUIRE(names == std::vector<std::string>{"corridor.svg", "straight_1.0.svg"});
    auto read = [&](const std::string& n) {
        std::ifstream in(dir + "/" + n);
        std::stringstream ss;
        ss << in.rdbuf();
        return ss.str();
    };
    const std::string straight = read("straight_1.0.svg"), corridor = read("corridor.svg");
    CHECK(straight.rfind("<svg", 0) == 0);
    CHECK(straight.find("</svg>") != std::string::npos);
    CHECK(straight.find("straight_1.0") != std::string::npos);
    // Two agents: the corridor's drawing holds both walkers' colours; the straight walk only the first.
    CHECK(corridor.find("#1f77b4") != std::string::npos);
    CHECK(corridor.find("#d62728") != std::string::npos);
    CHECK(straight.find("#d62728") == std::string::npos);
    CHECK(quality_run_in(dir, "quality --synthetic --scripts straight_1.0 --svg missing_folder").status == 2);
}
