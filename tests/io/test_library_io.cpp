// io/library_io: save -> load bit-identical (float and double), and every kind of bad file rejected with a clear
// message (truncated at every length, any flipped byte, wrong version, wrong scalar, lying counts).
#include <loco/io/library_io.hpp>

#include "io/test_library_io_fixture.hpp"
#include "support/test_support.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

namespace {

template <class Scalar>
bool bit_identical(const loco::motion_library<Scalar>& a, const loco::motion_library<Scalar>& b) {
    const auto &x = a.data(), &y = b.data();
    auto same = [](const auto& u, const auto& v) {
        return u.size() == v.size() && (u.empty() || std::memcmp(u.data(), v.data(), u.size() * sizeof(u[0])) == 0);
    };
    if (!same(x.coefficients, y.coefficients) || !same(x.trends, y.trends)) return false;
    if (x.description != y.description || x.harmonics != y.harmonics || x.channels.size() != y.channels.size()) return false;
    if (x.skeleton.joint_names != y.skeleton.joint_names || x.skeleton.parents != y.skeleton.parents ||
        x.skeleton.dof_count != y.skeleton.dof_count)
        return false;
    const auto &hx = x.skeleton.hierarchy, &hy = y.skeleton.hierarchy;
    if (!hx.same_hierarchy(hy, 0.0) || hx.file_to_world() != hy.file_to_world() || hx.unit_scale() != hy.unit_scale())
        return false;
    if (std::memcmp(x.file_to_world.data(), y.file_to_world.data(), sizeof(x.file_to_world)) != 0) return false;
    if (std::memcmp(x.base_rotation.data(), y.base_rotation.data(), sizeof(x.base_rotation)) != 0) return false;
    if (x.root_joint != y.root_joint || x.carrier_dofs != y.carrier_dofs || !same(x.carrier_values, y.carrier_values) ||
        std::memcmp(x.carrier_rotation.data(), y.carrier_rotation.data(), sizeof(x.carrier_rotation)) != 0 ||
        std::memcmp(x.carrier_position.data(), y.carrier_position.data(), sizeof(x.carrier_position)) != 0)
        return false;
    for (std::size_t j = 0; j < x.channels.size(); ++j)
        if (x.channels[j].name != y.channels[j].name || x.channels[j].kind != y.channels[j].kind ||
            x.channels[j].skeleton_dof != y.channels[j].skeleton_dof)
            return false;
    if (x.samples.size() != y.samples.size()) return false;
    for (std::size_t i = 0; i < x.samples.size(); ++i) {
        const auto &s = x.samples[i], &t = y.samples[i];
        const Scalar sv[5] = {s.v, s.omega, s.v_lateral, s.v_forward, s.period};
        const Scalar tv[5] = {t.v, t.omega, t.v_lateral, t.v_forward, t.period};
        if (s.name != t.name || s.backward != t.backward || std::memcmp(sv, tv, sizeof sv) != 0) return false;
        for (int f = 0; f < 2; ++f) {
            const auto &p = s.contacts[static_cast<std::size_t>(f)], &q = t.contacts[static_cast<std::size_t>(f)];
            if (p.size() != q.size()) return false;
            for (std::size_t k = 0; k < p.size(); ++k)
                if (std::memcmp(&p[k].start, &q[k].start, sizeof(Scalar)) || std::memcmp(&p[k].end, &q[k].end, sizeof(Scalar)))
                    return false;
        }
        if (s.warp.size() != t.warp.size()) return false;
        for (std::size_t k = 0; k < s.warp.size(); ++k)
            if (std::memcmp(&s.warp[k].time, &t.warp[k].time, sizeof(Scalar)) ||
                std::memcmp(&s.warp[k].registered, &t.warp[k].registered, sizeof(Scalar)))
                return false;
    }
    return true;
}

// Rewrites the checksum so that a payload edit reaches the payload parser.
void fix_checksum(std::string& bytes) {
    const auto sum = loco::detail::fnv1a64(reinterpret_cast<const unsigned char*>(bytes.data()) + loco::library_header_size,
                                           bytes.size() - loco::library_header_size);
    for (int i = 0; i < 8; ++i) bytes[32 + static_cast<std::size_t>(i)] = static_cast<char>((sum >> (8 * i)) & 0xffu);
}

}  // namespace

TEST_CASE_TEMPLATE("save -> load is bit-identical", Scalar, float, double) {
    const auto lib = loco_test::tiny_library<Scalar>();
    const std::string bytes = loco::serialize_library(lib);
    auto back = loco::deserialize_library<Scalar>(bytes, "mem");
    REQUIRE_MESSAGE(back.ok(), back.err().to_string());
    CHECK(bit_identical(lib, *back));
    CHECK(loco::serialize_library(*back) == bytes);
    // Through a file.
    const std::string path = "test_library_io_" + std::to_string(sizeof(Scalar)) + ".loco";
    REQUIRE(loco::save_library(lib, path).ok());
    auto loaded = loco::load_library<Scalar>(path);
    REQUIRE(loaded.ok());
    CHECK(bit_identical(lib, *loaded));
    auto info = loco::peek_library(path);
    REQUIRE(info.ok());
    CHECK(info->scalar_size == static_cast<int>(sizeof(Scalar)));
    CHECK(info->version == loco::library_format_version);
    std::remove(path.c_str());
    // Header fields at their documented offsets.
    CHECK(bytes.compare(0, 8, std::string("LOCOLIB\0", 8)) == 0);
    CHECK(static_cast<unsigned char>(bytes[8]) == 2);
    CHECK(static_cast<unsigned char>(bytes[12]) == 0x04);
    CHECK(static_cast<unsigned char>(bytes[15]) == 0x01);
    CHECK(static_cast<unsigned char>(bytes[16]) == sizeof(Scalar));
}

TEST_CASE("a library without hierarchy round-trips too") {
    const auto lib = loco_test::tiny_library<double>(3, 2, 2, false);
    CHECK(lib.data().skeleton.hierarchy.joint_count() == 0);
    auto back = loco::deserialize_library<double>(loco::serialize_library(lib));
    REQUIRE(back.ok());
    CHECK(bit_identical(lib, *back));
    CHECK(back->data().skeleton.hierarchy.joint_count() == 0);
}

TEST_CASE("every truncation is rejected, never a crash") {
    const std::string bytes = loco::serialize_library(loco_test::tiny_library<double>());
    for (std::size_t n = 0; n < bytes.size(); ++n) {
        auto r = loco::deserialize_library<double>(bytes.substr(0, n), "cut.loco");
        REQUIRE(!r.ok());
        CHECK(r.err().code == loco::error_code::corrupt);
        CHECK(r.err().to_string().find("cut.loco") == 0);
        if (n >= loco::library_header_size) CHECK(r.err().message.find("truncated") != std::string::npos);
    }
    auto r = loco::deserialize_library<double>(bytes + "x", "long.loco");
    REQUIRE(!r.ok());
    CHECK(r.err().message.find("trailing bytes") != std::string::npos);
}

TEST_CASE("every flipped byte is rejected") {
    const std::string bytes = loco::serialize_library(loco_test::tiny_library<float>());
    for (std::size_t i = 0; i < bytes.size(); ++i) {
        if (i >= 18 && i < 24) continue;  // reserved header bytes are not checked
        std::string bad = bytes;
        bad[i] = static_cast<char>(bad[i] ^ 0x20);
        auto r = loco::deserialize_library<float>(bad, "flip.loco");
        INFO("byte " << i);
        CHECK(!r.ok());
    }
}

TEST_CASE("wrong version and wrong scalar type give clear messages") {
    std::string bytes = loco::serialize_library(loco_test::tiny_library<double>());
    // A version 1 file (the file's root joint as the motion root) is refused, naming both versions.
    std::string v1 = bytes;
    v1[8] = 1;
    auto r = loco::deserialize_library<double>(v1, "v1.loco");
    REQUIRE(!r.ok());
    CHECK(r.err().code == loco::error_code::version_mismatch);
    CHECK(r.err().message.find("version 1") != std::string::npos);
    CHECK(r.err().message.find("reads version " + std::to_string(loco::library_format_version)) != std::string::npos);
    std::string v3 = bytes;
    v3[8] = 3;
    r = loco::deserialize_library<double>(v3, "v3.loco");
    REQUIRE(!r.ok());
    CHECK(r.err().message.find("version 3") != std::string::npos);
    auto f = loco::deserialize_library<float>(bytes, "d.loco");
    REQUIRE(!f.ok());
    CHECK(f.err().code == loco::error_code::version_mismatch);
    CHECK(f.err().message.find("double") != std::string::npos);
    std::string magic = bytes;
    magic[0] = 'X';
    r = loco::deserialize_library<double>(magic, "m.loco");
    REQUIRE(!r.ok());
    CHECK(r.err().message.find("not a loco motion library") != std::string::npos);
    CHECK(!loco::load_library<double>("/nonexistent/dir/x.loco").ok());
}

TEST_CASE("a payload that lies about its counts is rejected before allocating") {
    const std::string bytes = loco::serialize_library(loco_test::tiny_library<double>());
    // The description length (first payload field) set to 2^31, checksum repaired.
    std::string bad = bytes;
    bad[loco::library_header_size + 3] = static_cast<char>(0x80);
    fix_checksum(bad);
    auto r = loco::deserialize_library<double>(bad, "lie.loco");
    REQUIRE(!r.ok());
    CHECK(r.err().code == loco::error_code::corrupt);
    // Random payload bytes with a valid checksum: always an error or a valid library, never a crash.
    loco::splitmix64 rng(loco_test::logged_seed(77, "payload fuzz"));
    int rejected = 0;
    for (int it = 0; it < 2000; ++it) {
        std::string b = bytes;
        const std::size_t k = loco::library_header_size + rng.below(b.size() - loco::library_header_size);
        b[k] = static_cast<char>(rng.below(256));
        fix_checksum(b);
        auto x = loco::deserialize_library<double>(b, "fuzz.loco");
        if (!x.ok()) ++rejected;
        else CHECK(x->validate().ok());
    }
    CHECK(rejected > 0);
}

TEST_CASE("a file_to_world whose orthonormality check overflows to NaN is rejected") {
    // Finite entries near 1e300: R R^T holds inf - inf = NaN, so a test written as "error > tolerance" would pass it;
    // its determinant is +inf. Found by the library fuzzer.
    const auto lib = loco_test::tiny_library<double>();
    std::string bytes = loco::serialize_library(lib);
    const Eigen::Matrix3d& f = lib.data().skeleton.hierarchy.file_to_world();
    double row_major[9];
    for (int i = 0; i < 3; ++i)
        for (int c = 0; c < 3; ++c) row_major[3 * i + c] = f(i, c);
    const std::string needle(reinterpret_cast<const char*>(row_major), sizeof row_major);
    const std::size_t at = bytes.find(needle, loco::library_header_size);
    REQUIRE(at != std::string::npos);
    REQUIRE(bytes.find(needle, at + 1) == std::string::npos);
    const double huge[9] = {1e300, 1e300, 0, -1e300, 1e300, 0, 0, 0, 1};
    Eigen::Matrix3d m;
    for (int i = 0; i < 3; ++i)
        for (int c = 0; c < 3; ++c) m(i, c) = huge[3 * i + c];
    REQUIRE(std::isnan((m * m.transpose() - Eigen::Matrix3d::Identity()).norm()));
    REQUIRE(m.determinant() > 0);
    CHECK(!loco::is_proper_rotation(m));
    std::memcpy(&bytes[at], huge, sizeof huge);
    fix_checksum(bytes);
    auto r = loco::deserialize_library<double>(bytes, "nan.loco");
    REQUIRE(!r.ok());
    CHECK(r.err().message.find("file_to_world is not a proper rotation") != std::string::npos);
}
