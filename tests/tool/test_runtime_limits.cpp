// End-to-end: the walk-length bounds of `loco synth`, `follow`, `demo` and `bench-step` (absurd values are usage
// errors, at once, before any work or any output file), and `loco synth`'s streamed output (the same bytes as the
// in-memory path it takes with --svg; nothing left behind when an output cannot be written).
#include <loco/io/bvh.hpp>

#include "support/temp_dir.hpp"
#include "support/test_support.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <unistd.h>

namespace {

std::string limits_tmp() {
    static const std::string dir = loco_test::make_temp_dir("tool_limits");
    return dir;
}

struct limits_run {
    int status = -1;
    std::string err;
    double seconds = 0;
};

// Runs the tool with `args`; keeps stderr (the usage message) and the wall time.
limits_run run_limited(const std::string& args) {
    const std::string e = limits_tmp() + "/stderr.txt";
    const std::string cmd = "'" + loco_test::tool_path() + "' " + args + " > /dev/null 2> '" + e + "'";
    const auto t0 = std::chrono::steady_clock::now();
    const int rc = std::system(cmd.c_str());
    limits_run r;
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
    auto text = loco::read_text_file(e);
    if (text.ok()) r.err = *text;
    return r;
}

bool limits_file_exists(const std::string& p) { return ::access(p.c_str(), F_OK) == 0; }

const std::string& limits_library() {
    static const std::string path = [] {
        const std::string p = limits_tmp() + "/synthetic.loco";
        REQUIRE(loco_test::run_tool("build --synthetic -o '" + p + "'").status == 0);
        return p;
    }();
    return path;
}

std::string write_commands(const std::string& name, const std::string& rows) {
    const std::string p = limits_tmp() + "/" + name;
    std::FILE* f = std::fopen(p.c_str(), "wb");
    REQUIRE(f != nullptr);
    const std::string text = "t,v,omega,v_lateral\n" + rows;
    REQUIRE(std::fwrite(text.data(), 1, text.size(), f) == text.size());
    std::fclose(f);
    return p;
}

// `args` fails as a usage error (status 2) whose message holds `reason`, within a second, writing no `out`.
void check_refused(const std::string& args, const std::string& reason, const std::string& out) {
    CAPTURE(args);
    const limits_run r = run_limited(args);
    CHECK(r.status == 2);
    CHECK_MESSAGE(r.err.find(reason) != std::string::npos, r.err);
    CHECK(r.seconds < 5.0);  // refused up front (the unbounded run took seconds to reach gigabytes)
    CHECK_FALSE(limits_file_exists(out));
    CHECK_FALSE(limits_file_exists(out + ".partial0"));
}

}  // namespace

TEST_CASE("loco synth: absurd --duration / --fps are usage errors, before any work or output") {
    const std::string lib = "'" + limits_library() + "'";
    const std::string cmds = "'" + write_commands("walk.csv", "0,1.2,0,0\n2,1.0,0.3,0\n") + "'";
    const std::string out = limits_tmp() + "/refused.bvh";
    const std::string base = "synth " + lib + " --commands " + cmds + " -o '" + out + "'";
    check_refused(base + " --duration 1e12", "--duration must be in (0, 86400] s, got 1000000000000", out);
    check_refused(base + " --duration 86401", "--duration must be in (0, 86400] s", out);
    check_refused(base + " --duration -1", "--duration must be in (0, 86400] s", out);
    check_refused(base + " --duration inf", "--duration needs a number", out);
    check_refused(base + " --duration nan", "--duration needs a number", out);
    check_refused(base + " --duration 0.001", "rounds to 0 frames", out);
    check_refused(base + " --fps 1e9", "--fps must be in [10, 1000], got 1000000000", out);
    check_refused(base + " --fps 0", "--fps must be in [10, 1000]", out);
    check_refused(base + " --fps 9.99", "--fps must be in [10, 1000]", out);
    // Both in range, their product is not: 2 * 10^7 frames streamed, 1.2 * 10^6 kept for --svg.
    check_refused(base + " --fps 1000 --duration 20000", "at most 10000000", out);
    check_refused(base + " --duration 20000 --svg '" + limits_tmp() + "/x.svg'", "at most 1000000 when every frame is kept", out);
    // The default duration comes from the commands: a last row at t = 10^12 s is refused the same way.
    const std::string far = "'" + write_commands("far.csv", "0,1,0,0\n1e12,1,0,0\n") + "'";
    check_refused("synth " + lib + " --commands " + far + " -o '" + out + "'", "(0, 86400] s", out);
    // The largest accepted values pass the check (a short walk at the fps bound runs).
    REQUIRE(run_limited(base + " --duration 0.5 --fps 1000").status == 0);
    CHECK(limits_file_exists(out));
}

TEST_CASE("loco follow, demo, bench-step: the same bounds") {
    const std::string lib = "'" + limits_library() + "'";
    const std::string out = limits_tmp() + "/follow.bvh";
    const std::string path = limits_tmp() + "/far.path";
    {
        std::FILE* f = std::fopen(path.c_str(), "wb");
        REQUIRE(f != nullptr);
        std::fputs("straight 1e9 1.2\n", f);
        std::fclose(f);
    }
    check_refused("follow " + lib + " --path '" + path + "' -o '" + out + "'", "the walk (path + --extra) must be in (0, 86400] s", out);
    check_refused("follow " + lib + " --path '" + path + "' -o '" + out + "' --fps 2000", "--fps must be in [10, 1000]", out);
    check_refused("follow " + lib + " --path '" + path + "' -o '" + out + "' --extra 1e15", "--extra must be in [0, 86400] s", out);
    const std::string dir = limits_tmp() + "/demo";
    check_refused("demo --out '" + dir + "' --fps 1e6", "--fps must be in [10, 1000]", dir);
    check_refused("bench-step " + lib + " --agents 1e12", "--agents in [1, 100000]", limits_tmp() + "/none");
    check_refused("bench-step " + lib + " --steps 1e30", "--steps in [7, 10^8]", limits_tmp() + "/none");
}

TEST_CASE("loco synth: the streamed output equals the kept one (--svg), and a failed output leaves no file") {
    const std::string lib = "'" + limits_library() + "'";
    const std::string cmds = "'" + write_commands("turns.csv", "0,1.2,0,0\n2,1.0,0.5,0\n4,0.6,0,0.2\n") + "'";
    const std::string d = limits_tmp();
    REQUIRE(run_limited("synth " + lib + " --commands " + cmds + " -o '" + d + "/s.bvh' --trace '" + d + "/s.csv' --duration 9").status == 0);
    REQUIRE(run_limited("synth " + lib + " --commands " + cmds + " -o '" + d + "/k.bvh' --trace '" + d + "/k.csv' --svg '" + d +
                        "/k.svg' --duration 9").status == 0);
    auto s_bvh = loco::read_text_file(d + "/s.bvh"), k_bvh = loco::read_text_file(d + "/k.bvh");
    auto s_csv = loco::read_text_file(d + "/s.csv"), k_csv = loco::read_text_file(d + "/k.csv");
    REQUIRE((s_bvh.ok() && k_bvh.ok() && s_csv.ok() && k_csv.ok()));
    CHECK(*s_bvh == *k_bvh);
    CHECK(*s_csv == *k_csv);
    auto clip = loco::read_bvh(*s_bvh);
    REQUIRE(clip.ok());
    CHECK(clip->frame_count() == 540);
    // The trace cannot be created: the run fails and the BVH, already streaming, is not left behind either.
    const limits_run r = run_limited("synth " + lib + " --commands " + cmds + " -o '" + d + "/lost.bvh' --trace '" + d +
                                     "/no/such/dir/t.csv' --duration 3");
    CHECK(r.status == 1);
    CHECK_MESSAGE(r.err.find("no/such/dir/t.csv") != std::string::npos, r.err);
    CHECK_FALSE(limits_file_exists(d + "/lost.bvh"));
    CHECK_FALSE(limits_file_exists(d + "/lost.bvh.partial0"));
}
