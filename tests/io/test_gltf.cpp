// glTF writer (io/gltf.hpp): key times, the GLB container and the .gltf + .bin pair, bad input. The files written here
// go to loco_test::gltf_out_dir(), where .ci/steps/gltf.sh runs the Khronos glTF-Validator on them; the data inside
// (node transforms, animation values against forward kinematics) is read back by tinygltf in test_gltf_tinygltf.cpp.
#include <loco/io/gltf.hpp>

#include "io/test_gltf_fixture.hpp"
#include "support/test_support.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

namespace {

std::vector<std::uint8_t> gl_read_bytes(const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::uint32_t gl_u32(const std::vector<std::uint8_t>& b, std::size_t off) {
    REQUIRE(off + 4 <= b.size());
    return static_cast<std::uint32_t>(b[off]) | (static_cast<std::uint32_t>(b[off + 1]) << 8) |
           (static_cast<std::uint32_t>(b[off + 2]) << 16) | (static_cast<std::uint32_t>(b[off + 3]) << 24);
}

// The number after `"key":` at its first occurrence after `from` in `json` (-1 when absent).
double gl_json_number(const std::string& json, const std::string& key, std::size_t from = 0) {
    const std::size_t p = json.find("\"" + key + "\":", from);
    if (p == std::string::npos) return -1;
    return std::strtod(json.c_str() + p + key.size() + 3, nullptr);
}

struct gl_glb {
    std::string json;
    std::vector<std::uint8_t> bin;
};

// Splits a GLB file, checking its container: header, chunk types, lengths, 4-byte padding.
gl_glb gl_split_glb(const std::vector<std::uint8_t>& b) {
    gl_glb g;
    REQUIRE(b.size() >= 20);
    CHECK(gl_u32(b, 0) == 0x46546C67u);  // "glTF"
    CHECK(gl_u32(b, 4) == 2u);
    CHECK(gl_u32(b, 8) == b.size());
    const std::uint32_t jl = gl_u32(b, 12);
    CHECK(gl_u32(b, 16) == 0x4E4F534Au);  // "JSON"
    CHECK(jl % 4 == 0);
    REQUIRE(20 + jl <= b.size());
    g.json.assign(reinterpret_cast<const char*>(b.data()) + 20, jl);
    std::size_t off = 20 + jl;
    if (off < b.size()) {
        const std::uint32_t bl = gl_u32(b, off);
        CHECK(gl_u32(b, off + 4) == 0x004E4942u);  // "BIN\0"
        CHECK(bl % 4 == 0);
        REQUIRE(off + 8 + bl == b.size());
        g.bin.assign(b.begin() + static_cast<std::ptrdiff_t>(off + 8), b.end());
    }
    return g;
}

std::string gl_rtrim(std::string s) {
    while (!s.empty() && s.back() == ' ') s.pop_back();
    return s;
}

}  // namespace

TEST_CASE("gltf key times: strictly increasing in float32, 10 minutes at 60 fps and past float's resolution") {
    const std::size_t n = 600 * 60 + 1;
    const std::vector<float> t = loco::gltf_key_times(1.0 / 60, n);
    REQUIRE(t.size() == n);
    CHECK(t[0] == 0.0f);
    std::size_t bad = 0;
    double worst = 0;
    for (std::size_t f = 1; f < n; ++f) {
        bad += !(t[f] > t[f - 1]);
        const double exact = static_cast<double>(f) / 60;
        // Within half a float ulp of the exact time (computed in double, rounded once).
        worst = std::max(worst, std::abs(static_cast<double>(t[f]) - exact) /
                                    static_cast<double>(std::nextafter(t[f], 1e9f) - t[f]));
    }
    CHECK(bad == 0);
    CHECK(worst <= 0.5);
    CHECK(static_cast<double>(t.back()) == doctest::Approx(600.0).epsilon(1e-7));
    // Summing 1/60 in float drifts (the reason the times are computed in double): about 0.03 s after 10 minutes.
    float acc = 0;
    for (std::size_t f = 1; f < n; ++f) acc += 1.0f / 60;
    CHECK(std::abs(static_cast<double>(acc) - 600.0) > 1e-3);
    // Frames closer than float's spacing (1e-4 s at t = 1e4 s, where floats are 1e-3 apart) still get increasing keys.
    const std::vector<float> u = loco::gltf_key_times(1e-4, 100, 1e4);
    for (std::size_t f = 1; f < u.size(); ++f) CHECK(u[f] > u[f - 1]);
}

TEST_CASE("gltf writer: GLB container, and the .gltf + .bin pair holds the same JSON and buffer") {
    const auto rec = loco_test::gltf_walk<double>(4.0, 60, "walker");
    const auto& lib = loco_test::gltf_synthetic_library<double>().lib;
    loco::gltf_options opt;
    opt.boxes = loco::gltf_stage<double>({&rec});
    const std::string dir = loco_test::gltf_out_dir();
    const std::string glb = dir + "/synthetic_walk.glb", gltf = dir + "/synthetic walk.gltf";
    const auto w1 = loco::write_recording_gltf(glb, {&rec}, lib, opt);
    REQUIRE_MESSAGE(w1.ok(), w1.err().to_string());
    const auto w2 = loco::write_recording_gltf(gltf, {&rec}, lib, opt);
    REQUIRE_MESSAGE(w2.ok(), w2.err().to_string());
    CHECK_FALSE(loco_test::file_exists(glb + ".tmp"));

    const gl_glb g = gl_split_glb(gl_read_bytes(glb));
    CHECK(g.json.find("\"version\":\"2.0\"") != std::string::npos);
    CHECK(g.json.find("\"uri\"") == std::string::npos);
    const double byte_length = gl_json_number(g.json, "byteLength", g.json.find("\"buffers\""));
    CHECK(byte_length > 0);
    CHECK(static_cast<double>(g.bin.size()) >= byte_length);
    CHECK(static_cast<double>(g.bin.size()) < byte_length + 4);
    // One node per joint plus the walker's node, LINEAR samplers, rotations and the root's translation animated.
    const loco::skeleton& h = lib.skeleton().hierarchy;
    for (int j = 0; j < h.joint_count(); ++j) CHECK(g.json.find("{\"name\":\"" + h.name(j) + "\"") != std::string::npos);
    CHECK(g.json.find("\"interpolation\":\"LINEAR\"") != std::string::npos);
    CHECK(g.json.find("\"interpolation\":\"STEP\"") == std::string::npos);
    CHECK(g.json.find("\"path\":\"rotation\"") != std::string::npos);
    CHECK(g.json.find("\"path\":\"translation\"") != std::string::npos);
    CHECK(g.json.find("{\"name\":\"floor\"") != std::string::npos);

    // The .gltf: the same JSON with the buffer's uri (percent-encoded name of the .bin beside it), the same buffer.
    std::ifstream in(gltf, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string uri = ",\"uri\":\"synthetic%20walk.bin\"";
    const std::size_t p = text.find(uri);
    REQUIRE(p != std::string::npos);
    CHECK(text.substr(0, p) + text.substr(p + uri.size()) == gl_rtrim(g.json));
    const std::vector<std::uint8_t> bin = gl_read_bytes(dir + "/synthetic walk.bin");
    CHECK(static_cast<double>(bin.size()) == byte_length);
    CHECK(std::vector<std::uint8_t>(g.bin.begin(), g.bin.begin() + static_cast<std::ptrdiff_t>(bin.size())) == bin);
}

TEST_CASE("gltf writer: float recordings, several walkers with walls and a floor, a 10-minute recording at 60 fps") {
    const std::string dir = loco_test::gltf_out_dir();
    {
        const auto rec = loco_test::gltf_walk<float>(3.0, 30, "float_walker");
        const auto w = loco::write_recording_gltf(dir + "/synthetic_float_30fps.glb", {&rec},
                                                  loco_test::gltf_synthetic_library<float>().lib);
        REQUIRE_MESSAGE(w.ok(), w.err().to_string());
    }
    {
        auto a = loco_test::gltf_walk<double>(5.0, 60, "A");
        auto b = loco_test::gltf_walk<double>(6.0, 60, "B");  // a different length: its own key times
        const std::vector<std::array<double, 4>> walls{{{-1, -1.5, 8, -1.5}}, {{-1, 1.5, 8, 1.5}}};
        loco::gltf_options opt;
        opt.boxes = loco::gltf_stage<double>({&a, &b}, walls);
        REQUIRE(opt.boxes.size() == 3);
        CHECK(opt.boxes.back().floor);
        CHECK(opt.boxes.back().center.z() < 0);
        const std::string path = dir + "/two_walkers_walls.gltf";
        const auto w = loco::write_recording_gltf(path, {&a, &b}, loco_test::gltf_synthetic_library<double>().lib, opt);
        REQUIRE_MESSAGE(w.ok(), w.err().to_string());
        std::ifstream in(path, std::ios::binary);
        const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        for (const char* n : {"{\"name\":\"A\"", "{\"name\":\"B\"", "{\"name\":\"wall_0\"", "{\"name\":\"wall_1\"", "{\"name\":\"floor\""})
            CHECK(text.find(n) != std::string::npos);
    }
    {
        const auto rec = loco_test::gltf_walk<double>(600.0, 60, "walker");
        REQUIRE(rec.frame_count() == 36000);
        const auto w = loco::write_recording_gltf(dir + "/synthetic_10min_60fps.glb", {&rec},
                                                  loco_test::gltf_synthetic_library<double>().lib);
        REQUIRE_MESSAGE(w.ok(), w.err().to_string());
        const gl_glb g = gl_split_glb(gl_read_bytes(dir + "/synthetic_10min_60fps.glb"));
        // The time accessor's max is the last key, float(35999 / 60) (9 digits: a float round-trips).
        const std::size_t acc = g.json.find("\"type\":\"SCALAR\",\"min\":[0],\"max\":[");
        REQUIRE(acc != std::string::npos);
        CHECK(static_cast<float>(std::strtod(g.json.c_str() + g.json.find("\"max\":[", acc) + 7, nullptr)) ==
              static_cast<float>(35999.0 / 60));
    }
}

TEST_CASE("gltf writer: bad input gets a clear error and leaves nothing under the target name") {
    const auto& lib = loco_test::gltf_synthetic_library<double>().lib;
    const auto rec = loco_test::gltf_walk<double>(1.0, 30, "walker");
    // Not in gltf_out_dir(): the validator checks every glTF file there, and these are not glTF.
    char tmpl[] = "/tmp/loco_test_gltf_bad_XXXXXX";
    REQUIRE(::mkdtemp(tmpl) != nullptr);
    const std::string dir = tmpl;

    SUBCASE("a folder that does not exist") {
        const std::string p = dir + "/no/such/folder/out.glb";
        const auto w = loco::write_recording_gltf(p, {&rec}, lib);
        REQUIRE_FALSE(w.ok());
        CHECK(w.err().code == loco::error_code::io_error);
        CHECK(w.err().to_string().find(p) != std::string::npos);
        CHECK_FALSE(loco_test::file_exists(p));
    }
    SUBCASE("a target that cannot be replaced (a folder): the temporary file is removed, and the .bin too") {
        for (const std::string name : {"/is_a_folder.glb", "/is_a_folder.gltf"}) {
            const std::string p = dir + name;
            ::mkdir(p.c_str(), 0777);
            const auto w = loco::write_recording_gltf(p, {&rec}, lib);
            REQUIRE_FALSE(w.ok());
            CHECK(w.err().code == loco::error_code::io_error);
            CHECK(w.err().file == p);
            CHECK_FALSE(loco_test::file_exists(p + ".tmp"));
            CHECK_FALSE(loco_test::file_exists(dir + "/is_a_folder.bin"));
            CHECK_FALSE(loco_test::file_exists(dir + "/is_a_folder.bin.tmp"));
        }
    }
    SUBCASE("an empty recording: error, and an existing file keeps its content") {
        const std::string p = dir + "/empty.glb";
        { std::ofstream(p) << "old"; }
        loco::motion_recording<double> empty;
        empty.name = "nothing";
        empty.dofs = static_cast<std::size_t>(lib.dof_count());
        const auto w = loco::write_recording_gltf(p, {&empty}, lib);
        REQUIRE_FALSE(w.ok());
        CHECK(w.err().code == loco::error_code::invalid_argument);
        CHECK(w.err().message.find("empty") != std::string::npos);
        CHECK(w.err().file == p);
        const auto bytes = gl_read_bytes(p);
        CHECK(std::string(bytes.begin(), bytes.end()) == "old");
        CHECK_FALSE(loco_test::file_exists(p + ".tmp"));
    }
    SUBCASE("a library without a skeleton hierarchy") {
        loco::motion_library_data<double> d = lib.data();
        d.skeleton.hierarchy = loco::skeleton();
        auto bare = loco::motion_library<double>::create(std::move(d));
        REQUIRE(bare.ok());
        const std::string p = dir + "/no_hierarchy.gltf";
        const auto w = loco::write_recording_gltf(p, {&rec}, bare.value());
        REQUIRE_FALSE(w.ok());
        CHECK(w.err().code == loco::error_code::unsupported);
        CHECK(w.err().message.find("hierarchy") != std::string::npos);
        CHECK_FALSE(loco_test::file_exists(p));
        CHECK_FALSE(loco_test::file_exists(dir + "/no_hierarchy.bin"));
    }
    SUBCASE("rows that do not fit the skeleton, non-finite values, a name that is not .glb or .gltf") {
        auto short_rec = rec;
        short_rec.channels.pop_back();
        const auto w1 = loco::write_recording_gltf(dir + "/short.glb", {&short_rec}, lib);
        REQUIRE_FALSE(w1.ok());
        CHECK(w1.err().code == loco::error_code::mismatch);
        auto nan_rec = rec;
        nan_rec.channels[nan_rec.dofs * 3 + 7] = std::numeric_limits<double>::quiet_NaN();
        const auto w2 = loco::write_recording_gltf(dir + "/nan.glb", {&nan_rec}, lib);
        REQUIRE_FALSE(w2.ok());
        CHECK(w2.err().message.find("frame 3, channel 7 is not finite") != std::string::npos);
        const auto w3 = loco::write_recording_gltf(dir + "/walk.bvh", {&rec}, lib);
        REQUIRE_FALSE(w3.ok());
        CHECK(w3.err().code == loco::error_code::invalid_argument);
        for (const char* f : {"/short.glb", "/nan.glb", "/walk.bvh"}) CHECK_FALSE(loco_test::file_exists(dir + f));
    }
}
