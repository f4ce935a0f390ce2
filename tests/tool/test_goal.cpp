// `loco goal` end to end: a library with the velocity set of loco's synthetic walker (standing, straight, curves,
// turns on the spot, side and diagonal steps; analytic Fourier tables on a real hierarchy) is saved, the tool plans
// and walks to several goals, and the EXECUTED walk (the trace's moving frame) must end at the goal within 2 cm and
// 2 degrees at rest; the BVH parses back with as many frames as the trace; the SVG has the planned and executed paths.
#include <loco/core/angle.hpp>
#include <loco/io/bvh.hpp>
#include <loco/io/library_io.hpp>

#include "runtime/analytic_library.hpp"
#include "support/temp_dir.hpp"
#include "support/test_support.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace {

using loco_test::json_number;

constexpr double k_goal_pi = 3.14159265358979323846;

// A scratch directory, removed with its files when the test program exits.
struct scratch_dir {
    std::string path;
    ~scratch_dir() {
        if (!path.empty()) std::filesystem::remove_all(path);
    }
};

std::string temp_dir() {
    static scratch_dir dir;
    if (dir.path.empty()) dir.path = loco_test::make_temp_dir("goal");
    return dir.path;
}

std::string read_text(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

// Runs the tool; returns the exit status, stdout in `out`.
int run_tool(const std::string& args, std::string& out) {
    const std::string log = temp_dir() + "/stdout.txt";
    const std::string cmd = "'" + loco_test::tool_path() + "' " + args + " > '" + log + "' 2> '" + temp_dir() + "/stderr.txt'";
    const int rc = std::system(cmd.c_str());
    out = read_text(log);
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string library_file() {
    static std::string path;
    if (!path.empty()) return path;
    loco_test::analytic_options o;
    o.smooth = true;
    o.points.push_back({0, 0, 0});
    for (int i = 0; i < 7; ++i) o.points.push_back({0.4 + 0.2 * i, 0, 0});
    for (double r : {1.0, 2.0, 3.0})
        for (int s : {1, -1})
            for (double v : {0.5, 0.8, 1.1, 1.4}) o.points.push_back({v, s * v / r, 0});
    for (int s : {1, -1})
        for (double w : {0.3, 0.6, 0.9, 1.2}) o.points.push_back({0, s * w, 0});
    for (int s : {1, -1})
        for (double v : {0.15, 0.3, 0.45, 0.6}) o.points.push_back({v, 0, s * v});
    for (double v : {0.6, 0.9, 1.2})
        for (double deg : {25.0, 50.0})
            for (int s : {1, -1}) o.points.push_back({v, 0, s * v * std::sin(deg * k_goal_pi / 180)});
    const auto lib = loco_test::analytic_library<double>(o);
    path = temp_dir() + "/walker.loco";
    const auto w = loco::save_library(lib, path);
    REQUIRE_MESSAGE(w.ok(), w.err().to_string());
    return path;
}

struct trace_row {
    double t, x, y, theta, v, omega, v_lateral, v_forward;
};

std::vector<trace_row> read_trace(const std::string& path, std::string* header) {
    std::ifstream in(path);
    std::string line;
    std::getline(in, line);
    if (header) *header = line;
    std::vector<trace_row> rows;
    while (std::getline(in, line)) {
        std::vector<double> f;
        std::stringstream ss(line);
        std::string cell;
        while (std::getline(ss, cell, ',')) f.push_back(std::strtod(cell.c_str(), nullptr));
        REQUIRE(f.size() >= 10);
        rows.push_back({f[0], f[2], f[3], f[4], f[5], f[6], f[7], f[9]});
    }
    return rows;
}

}  // namespace

TEST_CASE("loco goal: the executed walk ends at the goal, at rest") {
    if (loco_test::tool_path().empty()) {
        MESSAGE("SKIPPED: the loco tool is not built");
        return;
    }
    const std::string lib = library_file();
    const double goals[][6] = {{0, 0, 0, 0, 0.6, 0},     {0, 0, 0, 6, 3, std::atan2(3.0, 6.0)}, {0, 0, 0, 2, -1, 1.0},
                               {1, 2, 0.5, -2, 0, 3.14}, {0, 0, 0, 0, 0, 1.57}};
    int index = 0;
    for (const auto& g : goals) {
        CAPTURE(index);
        const std::string base = temp_dir() + "/goal" + std::to_string(index++);
        char args[512];
        std::snprintf(args, sizeof args, "goal '%s' %.17g %.17g %.17g %.17g %.17g %.17g -o '%s.bvh' --svg '%s.svg' --trace '%s.csv'",
                      lib.c_str(), g[0], g[1], g[2], g[3], g[4], g[5], base.c_str(), base.c_str(), base.c_str());
        std::string out;
        const int rc = run_tool(args, out);
        MESSAGE(out);
        REQUIRE(rc == 0);
        CHECK(out.find("\"reached\":true") != std::string::npos);
        CHECK(out.find("\"status\":\"converged\"") != std::string::npos);
        // The trace (same format as `loco synth`): its last row is the executed end pose.
        std::string header;
        const auto rows = read_trace(base + ".csv", &header);
        CHECK(header.rfind("t,phase,x,y,theta,v,omega,v_lateral,clamped", 0) == 0);
        REQUIRE(rows.size() > 10);
        const auto& e = rows.back();
        const double pos_err = std::hypot(e.x - g[3], e.y - g[4]);
        const double head_err = std::abs(loco::angle_difference(e.theta, g[5]));
        CHECK(pos_err < 0.02);
        CHECK(head_err < 2 * k_goal_pi / 180);
        CHECK(json_number(out, "end_position_error") == doctest::Approx(pos_err).epsilon(1e-6));
        CHECK(std::abs(e.v) < 1e-9);
        CHECK(std::abs(e.omega) < 1e-9);
        CHECK(std::abs(e.v_lateral) < 1e-9);
        CHECK(std::hypot(rows.front().x - g[0], rows.front().y - g[1]) < 0.05);  // first frame: one step from the start
        // The executed walk follows the plan: its duration is within a few frames of the plan's plus the final phase.
        CHECK(json_number(out, "follow_time") < json_number(out, "duration") + 0.5);
        // The plan stays inside the hull: clamping, if any, is boundary round-off.
        CHECK(json_number(out, "max_clamp") < 1e-2);
        // The BVH parses back and has one frame per trace row.
        const auto clip = loco::read_bvh_file(base + ".bvh");
        REQUIRE_MESSAGE(clip.ok(), clip.err().to_string());
        CHECK(clip->frame_count() == rows.size());
        // The top view shows both paths (dashed plan, solid executed).
        const std::string svg = read_text(base + ".svg");
        CHECK(svg.find("stroke-dasharray") != std::string::npos);
        CHECK(svg.find("#d62728") != std::string::npos);
        CHECK(svg.find("#1f77b4") != std::string::npos);
        if (index == 1) {  // the 0.6 m side goal is executed with lateral steps
            double lat = 0, fwd = 0;
            for (std::size_t i = 1; i < rows.size(); ++i) {
                const double dt = rows[i].t - rows[i - 1].t;
                lat += std::abs(rows[i].v_lateral) * dt;
                fwd += std::abs(rows[i].v_forward) * dt;
            }
            MESSAGE("side goal executed: int|v_l| = " << lat << " m, int|v_f| = " << fwd << " m");
            CHECK(lat > 4 * fwd);
        }
    }
}

TEST_CASE("loco goal on the synthetic walker's library (built by loco build --synthetic)") {
    if (loco_test::tool_path().empty()) return;
    std::string out;
    const std::string lib = temp_dir() + "/synthetic.loco";
    REQUIRE(run_tool("build -o '" + lib + "' --synthetic", out) == 0);
    const std::string base = temp_dir() + "/synthetic_goal";
    REQUIRE(run_tool("goal '" + lib + "' 0 0 0 4 -2 -0.4636476090008061 -o '" + base + ".bvh' --trace '" + base + ".csv'", out) == 0);
    MESSAGE(out);
    CHECK(out.find("\"reached\":true") != std::string::npos);
    const auto rows = read_trace(base + ".csv", nullptr);
    REQUIRE(!rows.empty());
    CHECK(std::hypot(rows.back().x - 4, rows.back().y + 2) < 0.02);
    CHECK(std::abs(loco::angle_difference(rows.back().theta, -0.4636476090008061)) < 2 * k_goal_pi / 180);
    CHECK(json_number(out, "max_clamp") < 1e-2);
}

TEST_CASE("loco goal: bad usage and bad files exit with status 2") {
    if (loco_test::tool_path().empty()) return;
    std::string out;
    const std::string lib = library_file();
    CHECK(run_tool("goal '" + lib + "' 0 0 0 1 1 0", out) == 2);                              // no -o
    CHECK(run_tool("goal '" + lib + "' 0 0 zero 1 1 0 -o x.bvh", out) == 2);                  // not a number
    CHECK(run_tool("goal '" + lib + "' 0 0 0 1 1 -o x.bvh", out) == 2);                       // too few numbers
    CHECK(run_tool("goal '" + temp_dir() + "/missing.loco' 0 0 0 1 1 0 -o x.bvh", out) == 2);  // no library
    CHECK(run_tool("goal '" + lib + "' 0 0 0 1 1 0 -o x.bvh --nodes 3", out) == 2);           // bad option value
}
