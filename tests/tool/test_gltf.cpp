// End-to-end: `loco synth`, `follow`, `goal` write glTF 2.0 when -o ends in .glb or .gltf, and `loco demo` writes
// corridor.glb. The files go to $LOCO_GLTF_OUT_DIR/tool_test when set (.ci/steps/gltf.sh validates everything there),
// else to a temporary folder. Their content is checked in tests/io/test_gltf*.cpp; here: the right files, the
// container, the walkers and the stage in them, and errors for a path that cannot be written.
#include "support/temp_dir.hpp"
#include "support/test_support.hpp"

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>
#include <sys/stat.h>
#include <vector>

namespace {

std::string tg_tool_dir() {
    static const std::string dir = [] {
        if (const char* e = std::getenv("LOCO_GLTF_OUT_DIR"); e && *e) {
            ::mkdir(e, 0777);
            const std::string d = std::string(e) + "/tool_test";
            ::mkdir(d.c_str(), 0777);
            REQUIRE(loco_test::is_directory(d));
            return d;
        }
        return loco_test::make_temp_dir("tool_gltf");
    }();
    return dir;
}

std::string tg_read(const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

bool tg_exists(const std::string& p) {
    struct stat st {};
    return ::stat(p.c_str(), &st) == 0;
}

// "glTF", version 2, total length = file size.
void tg_check_glb(const std::string& p) {
    const std::string b = tg_read(p);
    REQUIRE(b.size() > 28);
    auto u32 = [&](std::size_t o) {
        return static_cast<std::uint32_t>(static_cast<unsigned char>(b[o])) |
               (static_cast<std::uint32_t>(static_cast<unsigned char>(b[o + 1])) << 8) |
               (static_cast<std::uint32_t>(static_cast<unsigned char>(b[o + 2])) << 16) |
               (static_cast<std::uint32_t>(static_cast<unsigned char>(b[o + 3])) << 24);
    };
    CHECK(b.compare(0, 4, "glTF") == 0);
    CHECK(u32(4) == 2u);
    CHECK(u32(8) == b.size());
    CHECK(b.compare(16, 4, "JSON") == 0);
}

const std::string& tg_library() {
    static const std::string p = [] {
        const std::string l = tg_tool_dir() + "/synthetic.loco";
        REQUIRE(loco_test::run_tool("build --synthetic -o '" + l + "'").status == 0);
        std::ofstream(tg_tool_dir() + "/commands.csv") << "t,v,omega,v_lateral\n0,1.0,0,0\n2,1.1,0.4,0\n";
        std::ofstream(tg_tool_dir() + "/path.txt") << "straight 1.5 1.0\narc 1.2 60d 1.0\n";
        return l;
    }();
    return p;
}

}  // namespace

TEST_CASE("loco synth / follow / goal -o OUT.glb or OUT.gltf write glTF 2.0 (chosen by the extension)") {
    if (loco_test::tool_path().empty()) {
        MESSAGE("SKIPPED: the loco tool is not built");
        return;
    }
    const std::string d = tg_tool_dir(), lib = tg_library();
    const auto s1 = loco_test::run_tool("synth '" + lib + "' --commands '" + d + "/commands.csv' --duration 4 -o '" + d + "/synth.glb'");
    REQUIRE(s1.status == 0);
    tg_check_glb(d + "/synth.glb");
    CHECK(tg_read(d + "/synth.glb").find("\"name\":\"synth\"") != std::string::npos);
    const auto s2 = loco_test::run_tool("synth '" + lib + "' --commands '" + d + "/commands.csv' --duration 4 -o '" + d + "/synth.gltf'");
    REQUIRE(s2.status == 0);
    const std::string json = tg_read(d + "/synth.gltf");
    CHECK(json.rfind("{\"asset\":{\"version\":\"2.0\"", 0) == 0);
    CHECK(json.find("\"uri\":\"synth.bin\"") != std::string::npos);
    CHECK(tg_exists(d + "/synth.bin"));
    // The BVH path is unchanged.
    REQUIRE(loco_test::run_tool("synth '" + lib + "' --commands '" + d + "/commands.csv' --duration 2 -o '" + d + "/synth_bvh.bvh'").status == 0);
    CHECK(tg_read(d + "/synth_bvh.bvh").rfind("HIERARCHY", 0) == 0);

    REQUIRE(loco_test::run_tool("follow '" + lib + "' --path '" + d + "/path.txt' -o '" + d + "/follow.glb'").status == 0);
    tg_check_glb(d + "/follow.glb");
    REQUIRE(loco_test::run_tool("goal '" + lib + "' 0 0 0 4 -2 -0.4636476090008061 -o '" + d + "/goal.gltf'").status == 0);
    CHECK(tg_read(d + "/goal.gltf").find("\"animations\"") != std::string::npos);
    CHECK(tg_exists(d + "/goal.bin"));

    // A folder that does not exist: an error, nothing written.
    const auto bad = loco_test::run_tool("synth '" + lib + "' --commands '" + d + "/commands.csv' --duration 1 -o '" + d + "/no/such/x.glb'");
    CHECK(bad.status != 0);
    CHECK_FALSE(tg_exists(d + "/no/such/x.glb"));
}

TEST_CASE("loco demo --out DIR writes DIR/corridor.glb: both walkers, the walls, a floor") {
    if (loco_test::tool_path().empty()) {
        MESSAGE("SKIPPED: the loco tool is not built");
        return;
    }
    const std::string d = tg_tool_dir() + "/demo";
    const auto r = loco_test::run_tool("demo --out '" + d + "'");
    REQUIRE(r.status == 0);
    CHECK(r.out.find("wrote " + d + "/corridor.glb") != std::string::npos);
    tg_check_glb(d + "/corridor.glb");
    const std::string b = tg_read(d + "/corridor.glb");
    for (const char* n : {"{\"name\":\"A\"", "{\"name\":\"B\"", "{\"name\":\"wall_0\"", "{\"name\":\"floor\"", "\"animations\""})
        CHECK(b.find(n) != std::string::npos);
    CHECK(tg_exists(d + "/A.bvh"));
    // The viewer page beside it, with the same glTF inline (its JSON chunk, with "</" escaped).
    const std::string html = tg_read(d + "/corridor.html");
    CHECK(r.out.find("wrote " + d + "/corridor.html") != std::string::npos);
    CHECK(html.rfind("<!DOCTYPE html>", 0) == 0);
    CHECK(html.find("window.loco_viewer") != std::string::npos);
    CHECK(html.find("{\"name\":\"wall_0\"") != std::string::npos);
}

TEST_CASE("loco view FILE -o PAGE.html: the viewer page of a .glb or a .gltf; errors for a missing file") {
    if (loco_test::tool_path().empty()) {
        MESSAGE("SKIPPED: the loco tool is not built");
        return;
    }
    const std::string d = tg_tool_dir(), lib = tg_library();
    REQUIRE(loco_test::run_tool("synth '" + lib + "' --commands '" + d + "/commands.csv' --duration 3 -o '" + d + "/view.glb'").status == 0);
    REQUIRE(loco_test::run_tool("synth '" + lib + "' --commands '" + d + "/commands.csv' --duration 3 -o '" + d + "/view.gltf'").status == 0);
    for (const char* in : {"/view.glb", "/view.gltf"}) {
        const std::string page = d + in + ".html";
        const auto r = loco_test::run_tool("view '" + d + in + "' -o '" + page + "'");
        REQUIRE(r.status == 0);
        REQUIRE(r.lines.size() == 1);
        CHECK(r.lines[0].find("\"output\":") != std::string::npos);
        const std::string html = tg_read(page);
        CHECK(html.find("window.loco_viewer") != std::string::npos);
        CHECK(html.find("<title>view") != std::string::npos);
    }
    CHECK(loco_test::run_tool("view '" + d + "/missing.glb' -o '" + d + "/missing.html'").status == 2);
    CHECK_FALSE(tg_exists(d + "/missing.html"));
    CHECK(loco_test::run_tool("view '" + d + "/view.glb'").status == 2);  // no -o
}
