// End-to-end: the `loco` tool's runtime commands on the built-in synthetic library.
#include <loco/io/bvh.hpp>

#include "support/temp_dir.hpp"
#include "support/test_support.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace {

using loco_test::json_number;

std::string tmp_dir() {
    static std::string dir = loco_test::make_temp_dir("tool_runtime");
    return dir;
}

// Runs the tool; returns the exit status and stdout.
int run(const std::string& args, std::string* out = nullptr) {
    const std::string o = tmp_dir() + "/stdout.txt";
    const std::string cmd = "\"" + loco_test::tool_path() + "\" " + args + " > \"" + o + "\" 2> \"" + tmp_dir() + "/stderr.txt\"";
    const int rc = std::system(cmd.c_str());
    if (out) {
        std::ifstream in(o);
        std::stringstream ss;
        ss << in.rdbuf();
        *out = ss.str();
    }
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::vector<std::map<std::string, std::string>> read_csv(const std::string& path) {
    std::ifstream in(path);
    std::string line;
    std::vector<std::string> head;
    std::vector<std::map<std::string, std::string>> rows;
    auto split = [](const std::string& s) {
        std::vector<std::string> v;
        std::stringstream ss(s);
        std::string f;
        while (std::getline(ss, f, ',')) v.push_back(f);
        return v;
    };
    if (std::getline(in, line)) head = split(line);
    while (std::getline(in, line)) {
        const auto f = split(line);
        std::map<std::string, std::string> r;
        for (std::size_t i = 0; i < head.size() && i < f.size(); ++i) r[head[i]] = f[i];
        rows.push_back(r);
    }
    return rows;
}

const std::string& synthetic_library() {
    static std::string lib = [] {
        const std::string p = tmp_dir() + "/synthetic.loco";
        REQUIRE(run("build --synthetic -o \"" + p + "\"") == 0);
        return p;
    }();
    return lib;
}

}  // namespace

TEST_CASE("loco demo: the corridor files exist, the BVH files parse back, A side-steps and B stops and turns right") {
    if (loco_test::tool_path().empty()) return;
    const std::string dir = tmp_dir() + "/demo";
    std::string out;
    REQUIRE(run("demo --out \"" + dir + "\"", &out) == 0);
    CHECK(out.find(dir + "/corridor.svg") != std::string::npos);
    CHECK(out.find("SYNTHETIC") == std::string::npos);  // the stdout says "synthetic" in lower case ...
    CHECK(out.find("synthetic") != std::string::npos);  // ... that it is
    for (const char* f : {"A.bvh", "B.bvh"}) {
        auto clip = loco::read_bvh_file(dir + "/" + f);
        REQUIRE_MESSAGE(clip.ok(), clip.err().to_string());
        CHECK(clip.value().frame_count() > 600);
        CHECK(clip.value().skeleton.find_joint("LeftUpLeg") >= 0);
    }
    const auto a = read_csv(dir + "/A_trace.csv"), b = read_csv(dir + "/B_trace.csv");
    REQUIRE(a.size() > 600);
    int side = 0, stop = 0, right = 0;
    for (const auto& r : a) side += std::abs(std::stod(r.at("v_lateral"))) > 0.2;
    for (const auto& r : b) {
        stop += std::stod(r.at("v")) == 0.0;
        right += std::stod(r.at("omega")) < -0.2;
    }
    MESSAGE("A side-step frames " << side << ", B stop frames " << stop << ", B right-turn frames " << right);
    CHECK(side > 30);
    CHECK(stop > 30);
    CHECK(right > 30);
    std::ifstream svg(dir + "/corridor.svg");
    std::string first;
    std::getline(svg, first);
    CHECK(first.rfind("<svg", 0) == 0);
}

TEST_CASE("loco synth + loco analyze: the synthesized motion moves as commanded (3 %, 0.03 near zero)") {
    if (loco_test::tool_path().empty()) return;
    const std::string& lib = synthetic_library();
    // (v, omega, v_lateral): at library samples (straight 1.0, curve r = 2 at 0.8, side step 0.3) and between them.
    const double cmds[][3] = {{1.0, 0.0, 0.0}, {0.8, 0.4, 0.0}, {0.3, 0.0, 0.3}, {0.9, 0.2, 0.0}, {0.6, 0.0, 0.3}, {0.5, 0.8, 0.1}};
    for (const auto& c : cmds) {
        const std::string csv = tmp_dir() + "/cmd.csv", bvh = tmp_dir() + "/synth.bvh";
        {
            std::ofstream o(csv);
            o << "t,v,omega,v_lateral\n0," << c[0] << "," << c[1] << "," << c[2] << "\n";
        }
        REQUIRE(run("synth \"" + lib + "\" --commands \"" + csv + "\" -o \"" + bvh + "\" --duration 8") == 0);
        std::string out;
        REQUIRE(run("analyze \"" + bvh + "\"", &out) == 0);
        const double v = json_number(out, "v"), om = json_number(out, "omega"), vl = json_number(out, "v_lateral");
        MESSAGE("command " << c[0] << " " << c[1] << " " << c[2] << " -> measured " << v << " " << om << " " << vl);
        auto ok = [](double measured, double want) { return std::abs(measured - want) <= std::max(0.03 * std::abs(want), 0.03); };
        CHECK(ok(v, c[0]));
        CHECK(ok(om, c[1]));
        CHECK(ok(vl, c[2]));
    }
}

TEST_CASE("loco synth --foot-lock on|off: the lock (default on) changes only the leg channels; bad values are usage errors") {
    if (loco_test::tool_path().empty()) return;
    const std::string& lib = synthetic_library();
    const std::string csv = tmp_dir() + "/lock_cmd.csv";
    {
        std::ofstream o(csv);
        o << "t,v,omega,v_lateral\n0,1.0,0,0\n3,0.8,0.4,0\n5,0.3,0,0.3\n";
    }
    const std::string on = tmp_dir() + "/lock_on.bvh", off = tmp_dir() + "/lock_off.bvh", dflt = tmp_dir() + "/lock_default.bvh";
    REQUIRE(run("synth \"" + lib + "\" --commands \"" + csv + "\" -o \"" + on + "\" --duration 7 --foot-lock on") == 0);
    REQUIRE(run("synth \"" + lib + "\" --commands \"" + csv + "\" -o \"" + off + "\" --duration 7 --foot-lock off") == 0);
    REQUIRE(run("synth \"" + lib + "\" --commands \"" + csv + "\" -o \"" + dflt + "\" --duration 7") == 0);
    auto a = loco::read_bvh_file(on), b = loco::read_bvh_file(off), c = loco::read_bvh_file(dflt);
    REQUIRE(a.ok());
    REQUIRE(b.ok());
    REQUIRE(c.ok());
    CHECK(a.value().frames == c.value().frames);  // on is the default
    REQUIRE(a.value().frames.size() == b.value().frames.size());
    const loco::skeleton& s = a.value().skeleton;
    std::vector<bool> leg(a.value().dof_count(), false);
    for (const char* j : {"LeftUpLeg", "LeftLeg", "LeftFoot", "RightUpLeg", "RightLeg", "RightFoot"}) {
        const int ji = s.find_joint(j);
        REQUIRE(ji >= 0);
        for (int i = 0; i < s.rotation_count(ji); ++i) leg[static_cast<std::size_t>(s.rotation_dof(ji, i))] = true;
    }
    std::size_t leg_changed = 0, other_changed = 0;
    for (std::size_t f = 0; f < a.value().frame_count(); ++f)
        for (std::size_t d = 0; d < a.value().dof_count(); ++d) {
            const bool differs = a.value().frame(f)[d] != b.value().frame(f)[d];
            (leg[d] ? leg_changed : other_changed) += differs ? 1 : 0;
        }
    MESSAGE("leg channel values changed by the lock: " << leg_changed);
    CHECK(leg_changed > 1000);
    CHECK(other_changed == 0);
    CHECK(run("synth \"" + lib + "\" --commands \"" + csv + "\" -o \"" + on + "\" --foot-lock maybe") == 2);
    std::string out;
    REQUIRE(run("bench-step \"" + lib + "\" --agents 20 --steps 70 --foot-lock on", &out) == 0);
    CHECK(out.find("\"foot_lock\":\"on\"") != std::string::npos);
    CHECK(json_number(out, "ns_per_agent_step_median") > 0);
    CHECK(run("bench-step \"" + lib + "\" --foot-lock yes") == 2);
    CHECK(run("demo --out \"" + tmp_dir() + "/demo_bad\" --foot-lock 1") == 2);
}

TEST_CASE("loco follow, bench-step and usage errors") {
    if (loco_test::tool_path().empty()) return;
    const std::string& lib = synthetic_library();
    const std::string path = tmp_dir() + "/path.txt";
    {
        std::ofstream o(path);
        o << "# a small tour\nstraight 2 1.0\narc 2 90d 0.8\nside 0.6 0.3\nturn -90d 0.8\nstop 1\nstraight 1 1.2\n";
    }
    std::string out;
    REQUIRE(run("follow \"" + lib + "\" --path \"" + path + "\" -o \"" + tmp_dir() + "/follow.bvh\" --trace \"" + tmp_dir() +
                    "/follow.csv\" --svg \"" + tmp_dir() + "/follow.svg\"",
                &out) == 0);
    const double dx = json_number(out, "x") - json_number(out, "path_end_x"), dy = json_number(out, "y") - json_number(out, "path_end_y");
    MESSAGE("follow: end " << std::hypot(dx, dy) << " m from the path's end");
    CHECK(std::hypot(dx, dy) < 0.3);
    REQUIRE(run("bench-step \"" + lib + "\" --agents 50 --steps 70", &out) == 0);
    CHECK(json_number(out, "ns_per_agent_step_median") > 0);
    CHECK(json_number(out, "agents") == 50);
    CHECK(json_number(out, "threads") == 1);
    REQUIRE(run("bench-step \"" + lib + "\" --agents 50 --steps 70 --threads 3", &out) == 0);  // a crowd on 3 threads
    CHECK(json_number(out, "threads") == 3);
    CHECK(json_number(out, "agent_steps_per_second") > 0);
    CHECK(json_number(out, "cpu_ns_per_agent_step_median") > 0);
    CHECK(run("bench-step \"" + lib + "\" --threads 0") == 2);
    CHECK(run("synth \"" + lib + "\" -o x.bvh") == 2);                            // no --commands
    CHECK(run("bench-step \"" + lib + "\" --scalar half") == 2);                  // bad scalar
    CHECK(run("demo --fps -3") == 2);
    {
        std::ofstream o(tmp_dir() + "/bad.csv");
        o << "t,v,omega,v_lateral\n0,1,0\n";
    }
    CHECK(run("synth \"" + lib + "\" --commands \"" + tmp_dir() + "/bad.csv\" -o \"" + tmp_dir() + "/b.bvh\"") == 2);
    {
        std::ofstream o(tmp_dir() + "/bad.txt");
        o << "straight 1 1\nwalk fast\n";
    }
    CHECK(run("follow \"" + lib + "\" --path \"" + tmp_dir() + "/bad.txt\" -o \"" + tmp_dir() + "/b.bvh\"") == 2);
    CHECK(run("synth /nonexistent.loco --commands x.csv -o y.bvh") == 2);
}
