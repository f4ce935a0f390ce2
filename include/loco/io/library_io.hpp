// Motion library files (.lib): save / load a motion_library<Scalar> in a versioned, checked binary format, and
// emit a C++ header holding a library as constexpr data (for builds with no file I/O). Offline: allocates.
//
// FILE FORMAT, version 2. All integers little-endian (written byte by byte, whatever the host order); scalars are
// the IEEE-754 bit patterns of the library's Scalar (binary32 or binary64), little-endian, so a save -> load round
// trip is bit-identical.
//
//   header (40 bytes)
//     0   8  magic "LOCOLIB\0"
//     8   4  u32 format version (2; version 1 files, which took the file's root joint as the motion root, are
//               refused with a message naming both versions)
//     12  4  u32 endianness tag 0x01020304 (bytes 04 03 02 01)
//     16  1  u8 scalar size in bytes (4 = float, 8 = double)
//     17  1  u8 scalar kind (1 = IEEE-754 binary)
//     18  2  u16 reserved (0)
//     20  4  u32 reserved (0)
//     24  8  u64 payload size in bytes
//     32  8  u64 checksum: FNV-1a 64 of the payload bytes
//   payload, in this order (str = u32 length + bytes; arrays are prefixed by a u64 count):
//     str description
//     skeleton: u32 joint count, per joint: str name, i32 parent; u64 dof_count; hierarchy (u8 present, then per
//         joint f64 x3 offset, u8 channel count, u8 channel types, u8 has end site, f64 x3 end site; f64 x9
//         file_to_world row-major; f64 unit scale — always binary64)
//     i32 root_joint, i32 x3 root_position_dofs, i32 x3 root_rotation_dofs, str root_rotation_order
//     u64 carrier DOF count, per carrier DOF: i32 dof, scalar value; scalar x4 carrier_rotation (w, x, y, z),
//         scalar x3 carrier_position
//     scalar x4 file_to_world (w, x, y, z), scalar x4 base_rotation (w, x, y, z)
//     u32 channel count, per channel: u8 kind, i32 skeleton_dof, str name
//     i32 harmonics K
//     u32 sample count, per sample: str name, scalar v, omega, v_lateral, v_forward, u8 backward, scalar period,
//         per foot (left, right): u32 interval count, per interval: scalar start, scalar end (registered phases);
//         u32 warp knot count (0 = identity warp), per knot: scalar time phase, scalar registered phase
//     u64 coefficient count, scalars (sample-major, then row, then channel: motion_library.hpp's layout)
//     u64 trend count, scalars
//   The payload must end exactly there. Counts are checked against the bytes left before anything is allocated.
//
// Rejected with a clear message, never a crash: a missing or short file, a bad magic (not a loco library), another
// format version, another endianness tag, another scalar type (load a double file with load_library<double>), a
// payload size that disagrees with the file size (truncated or with trailing bytes), a checksum mismatch (corrupt),
// any count that runs past the payload, and a library that fails motion_library::validate().
#ifndef LOCO_IO_LIBRARY_IO_HPP
#define LOCO_IO_LIBRARY_IO_HPP

#include <loco/core/result.hpp>
#include <loco/runtime/motion_library.hpp>
#include <loco/skeleton/skeleton.hpp>

#include <Eigen/Core>
#include <Eigen/LU>

#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace loco {

constexpr std::uint32_t library_format_version = 2;
constexpr std::size_t library_header_size = 40;

namespace detail {

inline std::uint64_t fnv1a64(const unsigned char* p, std::size_t n) noexcept {
    std::uint64_t h = 0xcbf29ce484222325ull;
    for (std::size_t i = 0; i < n; ++i) {
        h ^= p[i];
        h *= 0x100000001b3ull;
    }
    return h;
}

class byte_writer {
public:
    void u8(std::uint8_t v) { m_b.push_back(static_cast<char>(v)); }
    void u16(std::uint16_t v) { uint_le(v, 2); }
    void u32(std::uint32_t v) { uint_le(v, 4); }
    void u64(std::uint64_t v) { uint_le(v, 8); }
    void i32(int v) { u32(static_cast<std::uint32_t>(v)); }
    void str(const std::string& s) {
        u32(static_cast<std::uint32_t>(s.size()));
        m_b += s;
    }
    template <class Scalar>
    void scalar(Scalar v) {
        if constexpr (sizeof(Scalar) == 4) {
            std::uint32_t u;
            std::memcpy(&u, &v, 4);
            u32(u);
        } else {
            std::uint64_t u;
            std::memcpy(&u, &v, 8);
            u64(u);
        }
    }
    std::string& bytes() { return m_b; }

private:
    void uint_le(std::uint64_t v, int n) {
        for (int i = 0; i < n; ++i) m_b.push_back(static_cast<char>((v >> (8 * i)) & 0xffu));
    }
    std::string m_b;
};

// Bounds-checked reader: every read reports what it was reading and where when the payload runs out.
class byte_reader {
public:
    byte_reader(const unsigned char* p, std::size_t n, std::string file) : m_p(p), m_n(n), m_file(std::move(file)) {}
    bool ok() const noexcept { return m_error.code == error_code::ok; }
    const error& err() const noexcept { return m_error; }
    std::size_t left() const noexcept { return m_n - m_pos; }
    std::size_t pos() const noexcept { return m_pos; }

    std::uint64_t uint_le(int n, const char* what) {
        if (!need(static_cast<std::size_t>(n), what)) return 0;
        std::uint64_t v = 0;
        for (int i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(m_p[m_pos + static_cast<std::size_t>(i)]) << (8 * i);
        m_pos += static_cast<std::size_t>(n);
        return v;
    }
    std::uint8_t u8(const char* what) { return static_cast<std::uint8_t>(uint_le(1, what)); }
    std::uint32_t u32(const char* what) { return static_cast<std::uint32_t>(uint_le(4, what)); }
    std::uint64_t u64(const char* what) { return uint_le(8, what); }
    int i32(const char* what) { return static_cast<int>(static_cast<std::int32_t>(u32(what))); }
    std::string str(const char* what) {
        const std::uint32_t len = u32(what);
        if (!need(len, what)) return {};
        std::string s(reinterpret_cast<const char*>(m_p + m_pos), len);
        m_pos += len;
        return s;
    }
    template <class Scalar>
    Scalar scalar(const char* what) {
        Scalar v = 0;
        if constexpr (sizeof(Scalar) == 4) {
            const std::uint32_t u = u32(what);
            std::memcpy(&v, &u, 4);
        } else {
            const std::uint64_t u = u64(what);
            std::memcpy(&v, &u, 8);
        }
        return v;
    }
    // A count of items of at least `min_item_bytes` each: rejected when the payload cannot hold that many.
    std::size_t count(std::uint64_t n, std::size_t min_item_bytes, const char* what) {
        if (!ok()) return 0;
        if (min_item_bytes > 0 && n > left() / min_item_bytes) {
            fail("corrupt or truncated library: " + std::string(what) + " count " + std::to_string(n) +
                 " does not fit in the " + std::to_string(left()) + " bytes left at payload offset " + std::to_string(m_pos));
            return 0;
        }
        return static_cast<std::size_t>(n);
    }
    void fail(const std::string& m) {
        if (ok()) m_error = make_error(error_code::corrupt, m, m_file);
    }

private:
    bool need(std::size_t k, const char* what) {
        if (!ok()) return false;
        if (k > left()) {
            fail("truncated library: payload ends at offset " + std::to_string(m_n) + " while reading " + what +
                 " at offset " + std::to_string(m_pos));
            return false;
        }
        return true;
    }
    const unsigned char* m_p;
    std::size_t m_n, m_pos = 0;
    std::string m_file;
    error m_error;
};


// The full hierarchy (skeleton.hpp): u8 present; when 1, per joint (names and parents are the list above): f64 x3
// offset (metres, file axes), u8 channel count, u8 channel types, u8 has end site, f64 x3 end site; then f64 x9
// file_to_world (row-major), f64 unit_scale. Always binary64: the skeleton is double whatever the library's Scalar.
inline void write_f64(byte_writer& w, double v) { w.scalar<double>(v); }
inline void write_hierarchy(byte_writer& w, const skeleton& h) {
    w.u8(h.joint_count() > 0 ? 1 : 0);
    if (h.joint_count() == 0) return;
    for (int j = 0; j < h.joint_count(); ++j) {
        for (int a = 0; a < 3; ++a) write_f64(w, h.offset(j)[a]);
        w.u8(static_cast<std::uint8_t>(h.channel_count(j)));
        for (channel_type c : h.channels(j)) w.u8(static_cast<std::uint8_t>(c));
        w.u8(h.has_end_site(j) ? 1 : 0);
        for (int a = 0; a < 3; ++a) write_f64(w, h.end_site(j)[a]);
    }
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) write_f64(w, h.file_to_world()(r, c));
    write_f64(w, h.unit_scale());
}
inline bool read_hierarchy(byte_reader& r, const std::vector<std::string>& names, const std::vector<int>& parents,
                           skeleton& out) {
    const std::uint8_t present = r.u8("hierarchy flag");
    if (!r.ok()) return false;
    if (present == 0) return true;
    if (present != 1 || names.size() != parents.size()) {
        r.fail("corrupt library: bad hierarchy flag");
        return false;
    }
    if (r.count(names.size(), 3 * 8 + 2 + 3 * 8, "hierarchy joint") != names.size()) return false;
    skeleton s;
    for (std::size_t j = 0; j < names.size() && r.ok(); ++j) {
        Eigen::Vector3d off;
        for (int a = 0; a < 3; ++a) off[a] = r.scalar<double>("joint offset");
        const std::uint8_t nc = r.u8("joint channel count");
        if (nc > 6) {
            r.fail("corrupt library: joint with more than 6 channels");
            return false;
        }
        std::vector<channel_type> ch;
        for (int k = 0; k < nc; ++k) {
            const std::uint8_t c = r.u8("joint channel");
            if (c > 5) {
                r.fail("corrupt library: unknown channel type");
                return false;
            }
            ch.push_back(static_cast<channel_type>(c));
        }
        const bool has_end = r.u8("end site flag") != 0;
        Eigen::Vector3d end;
        for (int a = 0; a < 3; ++a) end[a] = r.scalar<double>("end site");
        if (!r.ok()) return false;
        auto added = s.add_joint(names[j], parents[j], off, ch);
        if (!added) {
            r.fail("corrupt library: hierarchy joint " + std::to_string(j) + ": " + added.err().message);
            return false;
        }
        if (has_end) s.set_end_site(*added, end);
    }
    Eigen::Matrix3d m;
    for (int i = 0; i < 3; ++i)
        for (int c = 0; c < 3; ++c) m(i, c) = r.scalar<double>("file_to_world");
    const double unit = r.scalar<double>("unit scale");
    if (!r.ok()) return false;
    if (!is_proper_rotation(m)) {
        r.fail("corrupt library: hierarchy file_to_world is not a proper rotation");
        return false;
    }
    if (!(unit > 0) || !std::isfinite(unit)) {
        r.fail("corrupt library: hierarchy unit scale must be > 0");
        return false;
    }
    s.set_file_to_world(m);
    s.set_unit_scale(unit);
    out = std::move(s);
    return true;
}

}  // namespace detail

// The payload + header bytes of a library.
template <class Scalar>
std::string serialize_library(const motion_library<Scalar>& lib) {
    const motion_library_data<Scalar>& d = lib.data();
    detail::byte_writer w;
    w.str(d.description);
    w.u32(static_cast<std::uint32_t>(d.skeleton.joint_names.size()));
    for (std::size_t j = 0; j < d.skeleton.joint_names.size(); ++j) {
        w.str(d.skeleton.joint_names[j]);
        w.i32(j < d.skeleton.parents.size() ? d.skeleton.parents[j] : -1);
    }
    w.u64(d.skeleton.dof_count);
    detail::write_hierarchy(w, d.skeleton.hierarchy);
    w.i32(d.root_joint);
    for (int k : d.root_position_dofs) w.i32(k);
    for (int k : d.root_rotation_dofs) w.i32(k);
    w.str(d.root_rotation_order);
    w.u64(d.carrier_dofs.size());
    for (std::size_t k = 0; k < d.carrier_dofs.size(); ++k) {
        w.i32(d.carrier_dofs[k]);
        w.scalar(k < d.carrier_values.size() ? d.carrier_values[k] : Scalar(0));
    }
    for (Scalar q : d.carrier_rotation) w.scalar(q);
    for (Scalar x : d.carrier_position) w.scalar(x);
    for (Scalar q : d.file_to_world) w.scalar(q);
    for (Scalar q : d.base_rotation) w.scalar(q);
    w.u32(static_cast<std::uint32_t>(d.channels.size()));
    for (const auto& c : d.channels) {
        w.u8(static_cast<std::uint8_t>(c.kind));
        w.i32(c.skeleton_dof);
        w.str(c.name);
    }
    w.i32(d.harmonics);
    w.u32(static_cast<std::uint32_t>(d.samples.size()));
    for (const auto& s : d.samples) {
        w.str(s.name);
        w.scalar(s.v);
        w.scalar(s.omega);
        w.scalar(s.v_lateral);
        w.scalar(s.v_forward);
        w.u8(s.backward ? 1 : 0);
        w.scalar(s.period);
        for (const auto& foot : s.contacts) {
            w.u32(static_cast<std::uint32_t>(foot.size()));
            for (const auto& iv : foot) {
                w.scalar(iv.start);
                w.scalar(iv.end);
            }
        }
        w.u32(static_cast<std::uint32_t>(s.warp.size()));
        for (const auto& k : s.warp) {
            w.scalar(k.time);
            w.scalar(k.registered);
        }
    }
    w.u64(d.coefficients.size());
    for (Scalar x : d.coefficients) w.scalar(x);
    w.u64(d.trends.size());
    for (Scalar x : d.trends) w.scalar(x);

    const std::string& payload = w.bytes();
    detail::byte_writer h;
    h.bytes() = std::string("LOCOLIB\0", 8);
    h.u32(library_format_version);
    h.u32(0x01020304u);
    h.u8(static_cast<std::uint8_t>(sizeof(Scalar)));
    h.u8(1);
    h.u16(0);
    h.u32(0);
    h.u64(payload.size());
    h.u64(detail::fnv1a64(reinterpret_cast<const unsigned char*>(payload.data()), payload.size()));
    return h.bytes() + payload;
}

struct library_file_info {
    std::uint32_t version = 0;
    int scalar_size = 0;  // 4 float, 8 double
    std::uint64_t payload_size = 0;
};

// Checks the header of `bytes` (magic, version, endianness, sizes, checksum). `file` names the file in errors.
inline result<library_file_info> check_library_header(const std::string& bytes, const std::string& file = {}) {
    if (bytes.size() < library_header_size)
        return make_error(error_code::corrupt,
                          "truncated library: " + std::to_string(bytes.size()) + " bytes, shorter than the " +
                              std::to_string(library_header_size) + "-byte header",
                          file);
    if (bytes.compare(0, 8, std::string("LOCOLIB\0", 8)) != 0)
        return make_error(error_code::corrupt, "not a loco motion library (bad magic; expected \"LOCOLIB\")", file);
    const auto* p = reinterpret_cast<const unsigned char*>(bytes.data());
    detail::byte_reader r(p + 8, library_header_size - 8, file);
    library_file_info info;
    info.version = r.u32("version");
    const std::uint32_t tag = r.u32("endianness tag");
    info.scalar_size = r.u8("scalar size");
    const int kind = r.u8("scalar kind");
    r.uint_le(2, "reserved");
    r.u32("reserved");
    info.payload_size = r.u64("payload size");
    const std::uint64_t sum = r.u64("checksum");
    if (info.version != library_format_version)
        return make_error(error_code::version_mismatch,
                          "library format version " + std::to_string(info.version) + ", this loco reads version " +
                              std::to_string(library_format_version) + " (rebuild the library with `loco build`)",
                          file);
    if (tag != 0x01020304u)
        return make_error(error_code::corrupt, "bad endianness tag in the library header (corrupt file)", file);
    if (kind != 1 || (info.scalar_size != 4 && info.scalar_size != 8))
        return make_error(error_code::corrupt, "unknown scalar type in the library header (corrupt file)", file);
    const std::uint64_t have = bytes.size() - library_header_size;
    if (info.payload_size != have)
        return make_error(error_code::corrupt,
                          (have < info.payload_size ? std::string("truncated library: ") : std::string("trailing bytes in library: ")) +
                              "the header announces " + std::to_string(info.payload_size) + " payload bytes, the file holds " +
                              std::to_string(have),
                          file);
    if (detail::fnv1a64(p + library_header_size, static_cast<std::size_t>(have)) != sum)
        return make_error(error_code::corrupt, "corrupt library: payload checksum mismatch", file);
    return info;
}

template <class Scalar>
result<motion_library<Scalar>> deserialize_library(const std::string& bytes, const std::string& file = {}) {
    auto info = check_library_header(bytes, file);
    if (!info) return info.err();
    if (info->scalar_size != static_cast<int>(sizeof(Scalar))) {
        const char* have = info->scalar_size == 4 ? "float" : "double";
        const char* want = sizeof(Scalar) == 4 ? "float" : "double";
        return make_error(error_code::version_mismatch,
                          std::string("library holds ") + have + " data, asked to load it as " + want + " (use load_library<" +
                              have + ">, or rebuild it for " + want + ")",
                          file);
    }
    detail::byte_reader r(reinterpret_cast<const unsigned char*>(bytes.data()) + library_header_size,
                          bytes.size() - library_header_size, file);
    motion_library_data<Scalar> d;
    const std::size_t S = sizeof(Scalar);
    d.description = r.str("description");
    const std::size_t joints = r.count(r.u32("joint count"), 8, "joint");
    for (std::size_t j = 0; j < joints && r.ok(); ++j) {
        d.skeleton.joint_names.push_back(r.str("joint name"));
        d.skeleton.parents.push_back(r.i32("joint parent"));
    }
    d.skeleton.dof_count = static_cast<std::size_t>(r.u64("dof count"));
    if (!detail::read_hierarchy(r, d.skeleton.joint_names, d.skeleton.parents, d.skeleton.hierarchy)) return r.err();
    d.root_joint = r.i32("root joint");
    for (int& k : d.root_position_dofs) k = r.i32("root position DOF");
    for (int& k : d.root_rotation_dofs) k = r.i32("root rotation DOF");
    d.root_rotation_order = r.str("root rotation order");
    const std::size_t carriers = r.count(r.u64("carrier DOF count"), 4 + S, "carrier DOF");
    for (std::size_t k = 0; k < carriers && r.ok(); ++k) {
        d.carrier_dofs.push_back(r.i32("carrier DOF"));
        d.carrier_values.push_back(r.scalar<Scalar>("carrier value"));
    }
    for (Scalar& q : d.carrier_rotation) q = r.scalar<Scalar>("carrier_rotation");
    for (Scalar& x : d.carrier_position) x = r.scalar<Scalar>("carrier_position");
    for (Scalar& q : d.file_to_world) q = r.scalar<Scalar>("file_to_world");
    for (Scalar& q : d.base_rotation) q = r.scalar<Scalar>("base_rotation");
    const std::size_t channels = r.count(r.u32("channel count"), 9, "channel");
    for (std::size_t j = 0; j < channels && r.ok(); ++j) {
        channel_info c;
        const std::uint8_t kind = r.u8("channel kind");
        if (kind > static_cast<std::uint8_t>(channel_kind::joint)) r.fail("corrupt library: unknown channel kind " + std::to_string(kind));
        c.kind = static_cast<channel_kind>(kind);
        c.skeleton_dof = r.i32("channel DOF");
        c.name = r.str("channel name");
        d.channels.push_back(std::move(c));
    }
    d.harmonics = r.i32("harmonics");
    const std::size_t samples = r.count(r.u32("sample count"), 4 + 5 * S + 1 + 12, "sample");
    for (std::size_t i = 0; i < samples && r.ok(); ++i) {
        sample_info<Scalar> s;
        s.name = r.str("sample name");
        s.v = r.scalar<Scalar>("v");
        s.omega = r.scalar<Scalar>("omega");
        s.v_lateral = r.scalar<Scalar>("v_lateral");
        s.v_forward = r.scalar<Scalar>("v_forward");
        s.backward = r.u8("backward flag") != 0;
        s.period = r.scalar<Scalar>("period");
        for (auto& foot : s.contacts) {
            const std::size_t m = r.count(r.u32("contact count"), 2 * S, "contact interval");
            for (std::size_t k = 0; k < m && r.ok(); ++k) {
                phase_interval<Scalar> iv;
                iv.start = r.scalar<Scalar>("contact start");
                iv.end = r.scalar<Scalar>("contact end");
                foot.push_back(iv);
            }
        }
        const std::size_t knots = r.count(r.u32("warp knot count"), 2 * S, "warp knot");
        for (std::size_t k = 0; k < knots && r.ok(); ++k) {
            warp_knot<Scalar> wk;
            wk.time = r.scalar<Scalar>("warp time phase");
            wk.registered = r.scalar<Scalar>("warp registered phase");
            s.warp.push_back(wk);
        }
        d.samples.push_back(std::move(s));
    }
    const std::size_t nc = r.count(r.u64("coefficient count"), S, "coefficient");
    d.coefficients.reserve(nc);
    for (std::size_t k = 0; k < nc && r.ok(); ++k) d.coefficients.push_back(r.scalar<Scalar>("coefficients"));
    const std::size_t nt = r.count(r.u64("trend count"), S, "trend");
    d.trends.reserve(nt);
    for (std::size_t k = 0; k < nt && r.ok(); ++k) d.trends.push_back(r.scalar<Scalar>("trends"));
    if (!r.ok()) return r.err();
    if (r.left() != 0)
        return make_error(error_code::corrupt,
                          "corrupt library: " + std::to_string(r.left()) + " unread bytes at the end of the payload", file);
    // Sizes the validator allocates by must be bounded by what the file holds.
    if (d.skeleton.dof_count > d.channels.size() + 6 || d.skeleton.parents.size() != d.skeleton.joint_names.size())
        return make_error(error_code::corrupt,
                          "corrupt library: skeleton DOF count " + std::to_string(d.skeleton.dof_count) +
                              " disagrees with the " + std::to_string(d.channels.size()) + " channels",
                          file);
    auto lib = motion_library<Scalar>::create(std::move(d));
    if (!lib) {
        error e = lib.err();
        e.code = error_code::corrupt;
        e.file = file;
        e.message = "library content is invalid: " + e.message;
        return e;
    }
    return lib;
}

inline result<std::string> read_file_bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return make_error(error_code::io_error, "cannot open library file for reading", path);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (in.bad()) return make_error(error_code::io_error, "error while reading the library file", path);
    return bytes;
}

template <class Scalar>
status_result save_library(const motion_library<Scalar>& lib, const std::string& path) {
    const std::string bytes = serialize_library(lib);
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    if (!out) return make_error(error_code::io_error, "cannot open library file for writing", path);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) return make_error(error_code::io_error, "error while writing the library file", path);
    return {};
}

template <class Scalar>
result<motion_library<Scalar>> load_library(const std::string& path) {
    auto bytes = read_file_bytes(path);
    if (!bytes) return bytes.err();
    return deserialize_library<Scalar>(*bytes, path);
}

// Header of a library file without loading it (to pick the Scalar to load with).
inline result<library_file_info> peek_library(const std::string& path) {
    auto bytes = read_file_bytes(path);
    if (!bytes) return bytes.err();
    return check_library_header(*bytes, path);
}

namespace detail {
template <class Scalar>
std::string hex_literal(Scalar v) {
    char b[64];
    if constexpr (sizeof(Scalar) == 4)
        std::snprintf(b, sizeof b, "%af", static_cast<double>(v));
    else
        std::snprintf(b, sizeof b, "%a", v);
    return b;
}
inline std::string cpp_string(const std::string& s) {
    std::string o = "\"";
    for (char ch : s) {
        const auto c = static_cast<unsigned char>(ch);
        if (c == '"' || c == '\\') {
            o += '\\';
            o += ch;
        } else if (c < 0x20 || c >= 0x7f) {
            char b[8];
            std::snprintf(b, sizeof b, "\\%03o", c);
            o += b;
        } else {
            o += ch;
        }
    }
    return o + "\"";
}
}  // namespace detail

// A self-contained C++17 header defining, in namespace `ns`, the library's data as constexpr arrays (scalars as
// hexadecimal floating literals, so values are bit-identical) and
//   inline loco::result<loco::motion_library<Scalar>> make_library();
// which needs only <loco/runtime/motion_library.hpp>: no file I/O at run time. `ns` must be a C++ identifier
// (nested names with :: are fine).
template <class Scalar>
std::string emit_library_header(const motion_library<Scalar>& lib, const std::string& ns) {
    const motion_library_data<Scalar>& d = lib.data();
    const std::string T = sizeof(Scalar) == 4 ? "float" : "double";
    std::string guard = "LOCO_GENERATED_LIBRARY_";
    for (char c : ns) guard += (std::isalnum(static_cast<unsigned char>(c)) ? static_cast<char>(std::toupper(static_cast<unsigned char>(c))) : '_');
    guard += "_HPP";
    std::string o;
    o += "// Generated by loco (io/library_io.hpp, emit_library_header): a motion library as constexpr data.\n";
    o += "// " + std::to_string(d.samples.size()) + " samples, " + std::to_string(d.channels.size()) + " channels, K = " +
         std::to_string(d.harmonics) + ", scalar " + T + ". Description: ";
    for (char c : d.description) o += (c == '\n' ? ' ' : c);
    o += "\n// Do not edit: regenerate with `loco build ... --emit-header FILE`.\n";
    o += "#ifndef " + guard + "\n#define " + guard + "\n\n#include <loco/runtime/motion_library.hpp>\n#include <loco/skeleton/skeleton.hpp>\n\n#include <Eigen/Core>\n\n#include <cstddef>\n#include <utility>\n#include <vector>\n\n";
    o += "namespace " + ns + " {\n\n";
    auto scalars = [&](const std::string& name, const std::vector<Scalar>& v) {
        o += "inline constexpr " + T + " " + name + "[] = {";
        for (std::size_t i = 0; i < v.size(); ++i) {
            if (i % 6 == 0) o += "\n    ";
            o += detail::hex_literal(v[i]) + ",";
        }
        if (v.empty()) o += "0";
        o += "\n};\ninline constexpr std::size_t " + name + "_count = " + std::to_string(v.size()) + ";\n";
    };
    scalars("coefficients", d.coefficients);
    scalars("trends", d.trends);
    o += "inline constexpr const char* joint_names[] = {";
    for (const auto& n : d.skeleton.joint_names) o += detail::cpp_string(n) + ", ";
    o += "nullptr};\ninline constexpr int joint_parents[] = {";
    for (int p : d.skeleton.parents) o += std::to_string(p) + ", ";
    o += "0};\ninline constexpr std::size_t joint_count = " + std::to_string(d.skeleton.joint_names.size()) + ";\n";
    o += "inline constexpr std::size_t dof_count = " + std::to_string(d.skeleton.dof_count) + ";\n";
    {
        const skeleton& h = d.skeleton.hierarchy;
        std::vector<double> offsets, ends, f2w;
        std::string counts, types, has_end;
        for (int j = 0; j < h.joint_count(); ++j) {
            for (int a = 0; a < 3; ++a) offsets.push_back(h.offset(j)[a]);
            for (int a = 0; a < 3; ++a) ends.push_back(h.end_site(j)[a]);
            counts += std::to_string(h.channel_count(j)) + ", ";
            for (channel_type c : h.channels(j)) types += std::to_string(static_cast<int>(c)) + ", ";
            has_end += h.has_end_site(j) ? "true, " : "false, ";
        }
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) f2w.push_back(h.file_to_world()(r, c));
        auto dbl = [&](const std::string& name, const std::vector<double>& v) {
            o += "inline constexpr double " + name + "[] = {";
            for (std::size_t i = 0; i < v.size(); ++i) o += (i % 6 == 0 ? "\n    " : "") + detail::hex_literal(v[i]) + ",";
            o += v.empty() ? "0};\n" : "\n};\n";
        };
        o += "// Hierarchy (metres, file axes); has_hierarchy false when the library was built without one.\n";
        o += std::string("inline constexpr bool has_hierarchy = ") + (h.joint_count() > 0 ? "true" : "false") + ";\n";
        dbl("joint_offsets", offsets);
        dbl("joint_end_sites", ends);
        o += "inline constexpr int joint_channel_counts[] = {" + counts + "0};\n";
        o += "inline constexpr int joint_channel_types[] = {" + types + "0};\n";
        o += "inline constexpr bool joint_has_end_site[] = {" + has_end + "false};\n";
        dbl("hierarchy_file_to_world", f2w);
        o += "inline constexpr double hierarchy_unit_scale = " + detail::hex_literal(h.unit_scale()) + ";\n";
    }
    o += "struct channel_row { int kind; int skeleton_dof; const char* name; };\n";
    o += "inline constexpr channel_row channels[] = {\n";
    for (const auto& c : d.channels)
        o += "    {" + std::to_string(static_cast<int>(c.kind)) + ", " + std::to_string(c.skeleton_dof) + ", " +
             detail::cpp_string(c.name) + "},\n";
    o += "};\ninline constexpr std::size_t channel_count = " + std::to_string(d.channels.size()) + ";\n";
    o += "struct sample_row { const char* name; " + T + " v, omega, v_lateral, v_forward; bool backward; " + T +
         " period; int contact_begin[2]; int contact_end[2]; int warp_begin; int warp_end; };\n";
    std::vector<Scalar> contacts, warps;
    std::string rows;
    for (const auto& s : d.samples) {
        const int wb = static_cast<int>(warps.size() / 2);
        for (const auto& k : s.warp) {
            warps.push_back(k.time);
            warps.push_back(k.registered);
        }
        const int we = static_cast<int>(warps.size() / 2);
        int b[2], e[2];
        for (int f = 0; f < 2; ++f) {
            b[f] = static_cast<int>(contacts.size() / 2);
            for (const auto& iv : s.contacts[static_cast<std::size_t>(f)]) {
                contacts.push_back(iv.start);
                contacts.push_back(iv.end);
            }
            e[f] = static_cast<int>(contacts.size() / 2);
        }
        rows += "    {" + detail::cpp_string(s.name) + ", " + detail::hex_literal(s.v) + ", " + detail::hex_literal(s.omega) +
                ", " + detail::hex_literal(s.v_lateral) + ", " + detail::hex_literal(s.v_forward) + ", " +
                (s.backward ? "true" : "false") + ", " + detail::hex_literal(s.period) + ", {" + std::to_string(b[0]) +
                ", " + std::to_string(b[1]) + "}, {" + std::to_string(e[0]) + ", " + std::to_string(e[1]) + "}, " +
                std::to_string(wb) + ", " + std::to_string(we) + "},\n";
    }
    scalars("contact_phases", contacts);
    scalars("warp_knots", warps);
    o += "inline constexpr sample_row samples[] = {\n" + rows + "};\n";
    o += "inline constexpr std::size_t sample_count = " + std::to_string(d.samples.size()) + ";\n";
    o += "inline constexpr int harmonics = " + std::to_string(d.harmonics) + ";\n";
    o += "inline constexpr int root_position_dofs[3] = {" + std::to_string(d.root_position_dofs[0]) + ", " +
         std::to_string(d.root_position_dofs[1]) + ", " + std::to_string(d.root_position_dofs[2]) + "};\n";
    o += "inline constexpr int root_rotation_dofs[3] = {" + std::to_string(d.root_rotation_dofs[0]) + ", " +
         std::to_string(d.root_rotation_dofs[1]) + ", " + std::to_string(d.root_rotation_dofs[2]) + "};\n";
    o += "inline constexpr const char* root_rotation_order = " + detail::cpp_string(d.root_rotation_order) + ";\n";
    o += "inline constexpr int root_joint = " + std::to_string(d.root_joint) + ";\n";
    {
        std::string dofs_list, values_list;
        for (std::size_t k = 0; k < d.carrier_dofs.size(); ++k) {
            dofs_list += std::to_string(d.carrier_dofs[k]) + ", ";
            values_list += detail::hex_literal(d.carrier_values[k]) + ", ";
        }
        o += "inline constexpr std::size_t carrier_count = " + std::to_string(d.carrier_dofs.size()) + ";\n";
        o += "inline constexpr int carrier_dofs[] = {" + dofs_list + "0};\n";
        o += "inline constexpr " + T + " carrier_values[] = {" + values_list + "0};\n";
        o += "inline constexpr " + T + " carrier_rotation[4] = {";
        for (Scalar q : d.carrier_rotation) o += detail::hex_literal(q) + ", ";
        o += "};\ninline constexpr " + T + " carrier_position[3] = {";
        for (Scalar x : d.carrier_position) o += detail::hex_literal(x) + ", ";
        o += "};\n";
    }
    o += "inline constexpr " + T + " file_to_world[4] = {";
    for (Scalar q : d.file_to_world) o += detail::hex_literal(q) + ", ";
    o += "};\ninline constexpr " + T + " base_rotation[4] = {";
    for (Scalar q : d.base_rotation) o += detail::hex_literal(q) + ", ";
    o += "};\ninline constexpr const char* description = " + detail::cpp_string(d.description) + ";\n\n";
    o += "// Builds the library from the arrays above (allocates once; validates).\n";
    o += "inline loco::result<loco::motion_library<" + T + ">> make_library() {\n";
    o += "    loco::motion_library_data<" + T + "> d;\n";
    o += "    d.description = description;\n";
    o += "    for (std::size_t j = 0; j < joint_count; ++j) {\n";
    o += "        d.skeleton.joint_names.push_back(joint_names[j]);\n";
    o += "        d.skeleton.parents.push_back(joint_parents[j]);\n    }\n";
    o += "    d.skeleton.dof_count = dof_count;\n";
    o += "    if (has_hierarchy) {\n";
    o += "        loco::skeleton h;\n";
    o += "        int next_type = 0;\n";
    o += "        for (std::size_t j = 0; j < joint_count; ++j) {\n";
    o += "            std::vector<loco::channel_type> ch;\n";
    o += "            for (int k = 0; k < joint_channel_counts[j]; ++k)\n";
    o += "                ch.push_back(static_cast<loco::channel_type>(joint_channel_types[next_type++]));\n";
    o += "            auto added = h.add_joint(joint_names[j], joint_parents[j],\n";
    o += "                                     Eigen::Vector3d(joint_offsets[3 * j], joint_offsets[3 * j + 1], joint_offsets[3 * j + 2]), ch);\n";
    o += "            if (!added) return added.err();\n";
    o += "            if (joint_has_end_site[j])\n";
    o += "                h.set_end_site(*added, Eigen::Vector3d(joint_end_sites[3 * j], joint_end_sites[3 * j + 1], joint_end_sites[3 * j + 2]));\n";
    o += "        }\n";
    o += "        Eigen::Matrix3d m;\n";
    o += "        for (int r = 0; r < 3; ++r)\n";
    o += "            for (int c = 0; c < 3; ++c) m(r, c) = hierarchy_file_to_world[3 * r + c];\n";
    o += "        h.set_file_to_world(m);\n";
    o += "        h.set_unit_scale(hierarchy_unit_scale);\n";
    o += "        d.skeleton.hierarchy = h;\n";
    o += "    }\n";
    o += "    for (int k = 0; k < 3; ++k) {\n";
    o += "        d.root_position_dofs[static_cast<std::size_t>(k)] = root_position_dofs[k];\n";
    o += "        d.root_rotation_dofs[static_cast<std::size_t>(k)] = root_rotation_dofs[k];\n    }\n";
    o += "    d.root_rotation_order = root_rotation_order;\n";
    o += "    d.root_joint = root_joint;\n";
    o += "    d.carrier_dofs.assign(carrier_dofs, carrier_dofs + carrier_count);\n";
    o += "    d.carrier_values.assign(carrier_values, carrier_values + carrier_count);\n";
    o += "    for (std::size_t k = 0; k < 4; ++k) d.carrier_rotation[k] = carrier_rotation[k];\n";
    o += "    for (std::size_t k = 0; k < 3; ++k) d.carrier_position[k] = carrier_position[k];\n";
    o += "    for (std::size_t k = 0; k < 4; ++k) {\n";
    o += "        d.file_to_world[k] = file_to_world[k];\n";
    o += "        d.base_rotation[k] = base_rotation[k];\n    }\n";
    o += "    for (const channel_row& c : channels)\n";
    o += "        d.channels.push_back({static_cast<loco::channel_kind>(c.kind), c.skeleton_dof, c.name});\n";
    o += "    d.harmonics = harmonics;\n";
    o += "    for (const sample_row& r : samples) {\n";
    o += "        loco::sample_info<" + T + "> s;\n";
    o += "        s.name = r.name;\n        s.v = r.v;\n        s.omega = r.omega;\n        s.v_lateral = r.v_lateral;\n";
    o += "        s.v_forward = r.v_forward;\n        s.backward = r.backward;\n        s.period = r.period;\n";
    o += "        for (std::size_t f = 0; f < 2; ++f)\n";
    o += "            for (int k = r.contact_begin[f]; k < r.contact_end[f]; ++k)\n";
    o += "                s.contacts[f].push_back({contact_phases[2 * k], contact_phases[2 * k + 1]});\n";
    o += "        for (int k = r.warp_begin; k < r.warp_end; ++k) s.warp.push_back({warp_knots[2 * k], warp_knots[2 * k + 1]});\n";
    o += "        d.samples.push_back(s);\n    }\n";
    o += "    d.coefficients.assign(coefficients, coefficients + coefficients_count);\n";
    o += "    d.trends.assign(trends, trends + trends_count);\n";
    o += "    return loco::motion_library<" + T + ">::create(std::move(d));\n}\n\n";
    o += "}  // namespace " + ns + "\n\n#endif\n";
    return o;
}

template <class Scalar>
status_result save_library_header(const motion_library<Scalar>& lib, const std::string& path, const std::string& ns) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    if (!out) return make_error(error_code::io_error, "cannot open header file for writing", path);
    out << emit_library_header(lib, ns);
    out.close();
    if (!out) return make_error(error_code::io_error, "error while writing the header file", path);
    return {};
}

}  // namespace loco

#endif
