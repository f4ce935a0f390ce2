// BVH (Biovision hierarchy) reader and writer. Offline API: allocates, returns loco::result with file, line, column.
//
// Reading gives a loco::motion_clip (skeleton/skeleton.hpp: offsets and position channels in METRES, FILE axes;
// rotations in RADIANS; frames one row-major table; file_to_world maps the file's axes to loco's z-up world).
//
// Accepted: CRLF or LF line ends, tabs, a UTF-8 byte order mark, scientific notation (any exponent width, e.g.
// 2.29867e-017), numbers like ".0083333" or "+1", any channel order, 0..6 channels on any joint, position channels on
// any joint (they REPLACE the matching component of the OFFSET, see skeleton.hpp), several ROOTs, blank lines in the
// motion data, joint names with spaces (the rest of the ROOT/JOINT line).
// Rejected, with line, column and reason: a missing HIERARCHY/MOTION keyword, a truncated hierarchy, a joint without
// OFFSET, an OFFSET or CHANNELS after a child, a channel count outside 0..6, an unknown or repeated channel, a
// duplicate joint name, nesting deeper than options.max_depth (default 256; the parser uses an explicit stack, never
// recursion), a joint name that breaks the name rule below, a non-integer or negative frame count, a non-numeric,
// non-finite or zero/negative frame time, a frame line with too few or too many values, a non-numeric or non-finite
// value, fewer or more frame lines than "Frames:" declares (memory is reserved from the bytes actually present, never
// from the declared count), a hierarchy without any channel.
// Names: a ROOT/JOINT name is the rest of its line with the blanks around it trimmed; it must be valid UTF-8 (no
// overlong form, surrogate or code point past U+10FFFF), hold no control byte (0x00-0x1F, tab included, or 0x7F)
// and no '{' or '}'. The error points at the offending byte. Channel names and the keywords (End Site, OFFSET, ...)
// are ASCII words: anything else there is an unknown channel or an unexpected word. Columns count bytes from 1.
// Bytes that are not printable UTF-8 are shown as \xNN in error messages, so a message is always printable text.
// Writing converts back to the file's units (clip.skeleton.unit_scale()) and degrees; read -> write -> read gives the
// same hierarchy and the same numbers to the printed precision (options.significant_digits). Files are written all or
// nothing (io/output_file.hpp); bvh_stream_writer writes the same bytes as write_bvh frame by frame, for motion too
// long to hold in memory.
#ifndef LOCO_IO_BVH_HPP
#define LOCO_IO_BVH_HPP

#include <loco/core/result.hpp>
#include <loco/core/span.hpp>
#include <loco/core/strict_fp.hpp>
#include <loco/io/output_file.hpp>
#include <loco/skeleton/skeleton.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

namespace loco {

// Length unit of a BVH file. guess: from the largest extent of the rest pose (offsets only, end sites included):
// < 5 -> metres, < 60 -> CMU units, < 500 -> centimetres, else millimetres (a human is ~1.2-2.2 m tall/wide).
enum class bvh_units : std::uint8_t { guess, metres, centimetres, millimetres, inches, cmu, custom };

inline const char* to_string(bvh_units u) noexcept {
    switch (u) {
        case bvh_units::guess: return "guess";
        case bvh_units::metres: return "m";
        case bvh_units::centimetres: return "cm";
        case bvh_units::millimetres: return "mm";
        case bvh_units::inches: return "in";
        case bvh_units::cmu: return "cmu";
        case bvh_units::custom: return "custom";
    }
    return "?";
}

// Metres per file unit (custom and guess have no fixed value: 0).
inline double unit_scale_of(bvh_units u) noexcept {
    switch (u) {
        case bvh_units::metres: return 1.0;
        case bvh_units::centimetres: return 0.01;
        case bvh_units::millimetres: return 0.001;
        case bvh_units::inches: return 0.0254;
        case bvh_units::cmu: return skeleton::cmu_unit;
        case bvh_units::guess:
        case bvh_units::custom: return 0.0;
    }
    return 0.0;
}

// What to do with a leading T-pose frame (the cgspeed converter added one to every CMU 07/08 file).
// detect: drop frame 0 when all its rotation values are whole degrees and frame 1's are not.
enum class bvh_tpose : std::uint8_t { keep, drop, detect };

enum class bvh_up_axis : std::uint8_t {
    y,  // (x, y, z)_file -> (z, x, y)_world: file +Z forward -> world +x, file +X (left) -> +y, file +Y -> +z
    z,  // file axes are world axes
};

struct bvh_read_options {
    bvh_units units = bvh_units::guess;
    double custom_unit_scale = 1.0;  // metres per file unit when units == custom (finite, > 0)
    bvh_tpose leading_tpose = bvh_tpose::keep;
    bvh_up_axis up_axis = bvh_up_axis::y;
    int max_depth = 256;        // deepest joint nesting accepted (a root is depth 1)
    int max_joints = 100000;    // more joints than this is an error
};

// Facts about a read, for reports (loco bvh-info).
struct bvh_read_report {
    bvh_units units = bvh_units::guess;  // the unit used (never `guess` after a successful read)
    double rest_extent = 0;              // largest rest-pose extent in file units (what the guess looked at)
    std::uint64_t declared_frames = 0;   // "Frames:" as written
    bool tpose_detected = false;         // frame 0 looked like an added T-pose (whole degrees), whatever the option
    bool tpose_dropped = false;
};

namespace detail {

class bvh_parser {
public:
    bvh_parser(std::string_view text, const bvh_read_options& opt, std::string file)
        : m_p(text.data()), m_end(text.data() + text.size()), m_line_start(text.data()), m_opt(opt),
          m_file(std::move(file)) {}

    result<motion_clip> run(bvh_read_report* report) {
        motion_clip clip;
        if (m_end - m_p >= 3 && static_cast<unsigned char>(m_p[0]) == 0xEF &&
            static_cast<unsigned char>(m_p[1]) == 0xBB && static_cast<unsigned char>(m_p[2]) == 0xBF) {
            m_p += 3;
            m_line_start = m_p;
        }
        if (!(m_opt.max_depth >= 1)) return fail_here("options.max_depth must be at least 1");
        if (m_opt.units == bvh_units::custom && !(std::isfinite(m_opt.custom_unit_scale) && m_opt.custom_unit_scale > 0))
            return make_error(error_code::invalid_argument, "custom unit scale must be finite and > 0", m_file);
        std::string_view w = word();
        if (w != "HIERARCHY") return fail_at(w, "expected 'HIERARCHY' at the start of the file");
        if (auto r = parse_hierarchy(clip.skeleton); !r) return r.err();
        if (clip.skeleton.dof_count() == 0) return fail_here("the hierarchy declares no channels");

        // Units.
        bvh_read_report rep;
        rep.rest_extent = rest_extent(clip.skeleton);
        bvh_units u = m_opt.units;
        if (u == bvh_units::guess) {
            const double e = rep.rest_extent;
            u = e < 5 ? bvh_units::metres : e < 60 ? bvh_units::cmu : e < 500 ? bvh_units::centimetres
                                                                              : bvh_units::millimetres;
        }
        rep.units = u;
        const double scale = u == bvh_units::custom ? m_opt.custom_unit_scale : unit_scale_of(u);
        skeleton& s = clip.skeleton;
        s.set_unit_scale(scale);
        for (int j = 0; j < s.joint_count(); ++j) {
            s.set_offset(j, s.offset(j) * scale);
            if (s.has_end_site(j)) s.set_end_site(j, s.end_site(j) * scale);
        }
        if (m_opt.up_axis == bvh_up_axis::z) s.set_file_to_world(Eigen::Matrix3d::Identity());

        // Per-DOF factor: file unit -> metres, degrees -> radians.
        std::vector<double> factor(static_cast<std::size_t>(s.dof_count()));
        for (int j = 0; j < s.joint_count(); ++j) {
            const auto ch = s.channels(j);
            for (std::size_t i = 0; i < ch.size(); ++i)
                factor[static_cast<std::size_t>(s.first_dof(j)) + i] =
                    is_position(ch[i]) ? scale : 3.14159265358979323846264338327950288 / 180.0;
        }

        // MOTION header.
        w = word();
        if (w != "MOTION") return fail_at(w, w.empty() ? "truncated hierarchy: expected 'MOTION'"
                                                       : "expected 'MOTION' or 'ROOT' after the hierarchy");
        w = word();
        if (w == "Frames") {
            w = word();
            if (w != ":") return fail_at(w, "expected ':' after 'Frames'");
        } else if (w != "Frames:") {
            return fail_at(w, "expected 'Frames:' after MOTION");
        }
        w = word();
        std::uint64_t declared = 0;
        {
            const auto r = std::from_chars(w.data(), w.data() + w.size(), declared);
            if (w.empty() || r.ec != std::errc() || r.ptr != w.data() + w.size())
                return fail_at(w, "frame count '" + std::string(w) + "' is not a non-negative integer");
        }
        rep.declared_frames = declared;
        w = word();
        if (w != "Frame") return fail_at(w, "expected 'Frame Time:'");
        w = word();
        if (w == "Time") {
            w = word();
            if (w != ":") return fail_at(w, "expected ':' after 'Frame Time'");
        } else if (w != "Time:") {
            return fail_at(w, "expected 'Frame Time:'");
        }
        w = word();
        double ft = 0;
        if (!parse_double(w, ft)) return fail_at(w, "frame time '" + std::string(w) + "' is not a number");
        if (!std::isfinite(ft)) return fail_at(w, "frame time is not finite");
        if (!(ft > 0)) return fail_at(w, "frame time must be > 0, got " + std::string(w));
        clip.frame_time = ft;
        // The rest of the Frame Time line must be blank.
        skip_blanks();
        if (m_p < m_end && *m_p != '\n') return fail_here("unexpected text after the frame time");
        if (m_p < m_end) newline();

        // Data: one frame per non-blank line.
        const std::size_t dofs = static_cast<std::size_t>(s.dof_count());
        {
            // Each value takes at least 2 bytes (a digit and a separator): reserve from the bytes present.
            const auto avail = static_cast<std::uint64_t>(m_end - m_p) / 2 + 1;
            const std::uint64_t want = declared > avail / dofs ? avail : declared * dofs;
            clip.frames.reserve(static_cast<std::size_t>(std::min<std::uint64_t>(want, avail)));
        }
        std::uint64_t found = 0;
        while (m_p < m_end) {
            std::size_t count = 0;
            const int line = m_line;
            for (;;) {
                while (m_p < m_end && (*m_p == ' ' || *m_p == '\t' || *m_p == '\r')) ++m_p;
                if (m_p >= m_end || *m_p == '\n') break;
                const char* start = m_p;
                const char* q = m_p;
                if (*q == '+') ++q;
                double v = 0;
                const auto r = std::from_chars(q, m_end, v);
                if (r.ec == std::errc::result_out_of_range)
                    return fail_ptr(start, "value '" + token_at(start) + "' is out of range (not finite)");
                if (r.ec != std::errc() || (r.ptr < m_end && !is_space(*r.ptr)))
                    return fail_ptr(start, "non-numeric value '" + token_at(start) + "' in frame " +
                                               std::to_string(found + 1));
                if (!std::isfinite(v))
                    return fail_ptr(start, "non-finite value '" + token_at(start) + "' in frame " +
                                               std::to_string(found + 1));
                if (count == dofs)
                    return fail_ptr(start, "too many values on frame line " + std::to_string(found + 1) +
                                               ": expected " + std::to_string(dofs));
                if (found >= declared)
                    return fail_ptr(start, "more frame lines than 'Frames: " + std::to_string(declared) +
                                               "' declares");
                clip.frames.push_back(v * factor[count]);
                ++count;
                m_p = r.ptr;
            }
            if (count != 0) {
                if (count < dofs) {
                    error e = make_error(error_code::parse_error,
                                         "too few values on frame line " + std::to_string(found + 1) + ": " +
                                             std::to_string(count) + " of " + std::to_string(dofs),
                                         m_file, line, column(m_p));
                    return e;
                }
                ++found;
            }
            if (m_p < m_end) newline();
        }
        if (found < declared)
            return fail_here("truncated motion data: 'Frames: " + std::to_string(declared) + "' declared, " +
                             std::to_string(found) + " frame lines found");

        // Leading T-pose.
        if (found >= 2) {
            bool whole0 = true, whole1 = true;
            for (int j = 0; j < s.joint_count(); ++j)
                for (int i = 0; i < s.rotation_count(j); ++i) {
                    const auto d = static_cast<std::size_t>(s.rotation_dof(j, i));
                    const double deg0 = clip.frames[d] * (180.0 / 3.14159265358979323846264338327950288);
                    const double deg1 = clip.frames[dofs + d] * (180.0 / 3.14159265358979323846264338327950288);
                    whole0 = whole0 && std::abs(deg0 - std::round(deg0)) < 1e-6;
                    whole1 = whole1 && std::abs(deg1 - std::round(deg1)) < 1e-6;
                }
            rep.tpose_detected = whole0 && !whole1;
        }
        const bool drop = found >= 1 && (m_opt.leading_tpose == bvh_tpose::drop ||
                                         (m_opt.leading_tpose == bvh_tpose::detect && rep.tpose_detected));
        if (drop) {
            clip.frames.erase(clip.frames.begin(), clip.frames.begin() + static_cast<std::ptrdiff_t>(dofs));
            rep.tpose_dropped = true;
        }
        if (report) *report = rep;
        return clip;
    }

private:
    static bool is_space(char c) noexcept { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

    void newline() noexcept {  // at '\n'
        ++m_p;
        ++m_line;
        m_line_start = m_p;
    }
    void skip_blanks() noexcept {
        while (m_p < m_end && (*m_p == ' ' || *m_p == '\t' || *m_p == '\r')) ++m_p;
    }
    void skip_space() noexcept {
        for (;;) {
            skip_blanks();
            if (m_p < m_end && *m_p == '\n')
                newline();
            else
                break;
        }
    }
    // Next whitespace-separated word (empty at the end of the input); m_word_ptr is where it starts.
    std::string_view word() noexcept {
        skip_space();
        const char* b = m_p;
        while (m_p < m_end && !is_space(*m_p)) ++m_p;
        m_word_ptr = b;
        return std::string_view(b, static_cast<std::size_t>(m_p - b));
    }
    // The rest of the current line, trimmed (a joint name).
    std::string_view rest_of_line() noexcept {
        skip_blanks();
        const char* b = m_p;
        while (m_p < m_end && *m_p != '\n') ++m_p;
        const char* e = m_p;
        while (e > b && is_space(e[-1])) --e;
        m_word_ptr = b;
        return std::string_view(b, static_cast<std::size_t>(e - b));
    }
    int column(const char* at) const noexcept { return static_cast<int>(at - m_line_start) + 1; }
    std::string token_at(const char* at) const {
        const char* e = at;
        while (e < m_end && !is_space(*e) && e - at < 40) ++e;
        return std::string(at, static_cast<std::size_t>(e - at));
    }
    // `at` must be on the current line.
    error fail_ptr(const char* at, const std::string& reason) const {
        return make_error(error_code::parse_error, printable(reason), m_file, m_line, column(at));
    }
    error fail_at(std::string_view w, std::string reason) const {
        if (w.empty()) {
            if (reason.rfind("truncated", 0) != 0) reason = "unexpected end of file: " + reason;
            return fail_ptr(m_p, reason);
        }
        return fail_ptr(m_word_ptr, reason);
    }
    error fail_here(const std::string& reason) const { return fail_ptr(m_p, reason); }

    // Length of the UTF-8 sequence at s[i] (1..4), or 0 when the bytes there are not valid UTF-8.
    static std::size_t utf8_length(std::string_view s, std::size_t i) noexcept {
        const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
        const unsigned c = b(i);
        if (c < 0x80) return 1;
        std::size_t n = 0;
        unsigned lo = 0x80, hi = 0xBF;  // allowed range of the second byte (excludes overlongs and surrogates)
        if (c >= 0xC2 && c <= 0xDF) n = 2;
        else if (c == 0xE0) { n = 3; lo = 0xA0; }
        else if (c >= 0xE1 && c <= 0xEC) n = 3;
        else if (c == 0xED) { n = 3; hi = 0x9F; }
        else if (c >= 0xEE && c <= 0xEF) n = 3;
        else if (c == 0xF0) { n = 4; lo = 0x90; }
        else if (c >= 0xF1 && c <= 0xF3) n = 4;
        else if (c == 0xF4) { n = 4; hi = 0x8F; }
        else return 0;
        if (s.size() - i < n) return 0;
        if (b(i + 1) < lo || b(i + 1) > hi) return 0;
        for (std::size_t k = 2; k < n; ++k)
            if (b(i + k) < 0x80 || b(i + k) > 0xBF) return 0;
        return n;
    }
    static bool is_control(unsigned char c) noexcept { return c < 0x20 || c == 0x7F; }

    // `s` with control bytes and bytes that are not valid UTF-8 written as \xNN (for messages).
    static std::string printable(std::string_view s) {
        std::string o;
        o.reserve(s.size());
        for (std::size_t i = 0; i < s.size();) {
            const std::size_t n = utf8_length(s, i);
            const auto c = static_cast<unsigned char>(s[i]);
            if (n == 0 || (n == 1 && is_control(c))) {
                static const char hex[] = "0123456789ABCDEF";
                o += "\\x";
                o += hex[c >> 4];
                o += hex[c & 15];
                ++i;
            } else {
                o.append(s.data() + i, n);
                i += n;
            }
        }
        return o;
    }

    // Checks a ROOT/JOINT name against the name rule (see the top of this file); the error points at the bad byte.
    result<void> check_name(std::string_view name, const char* at) const {
        for (std::size_t i = 0; i < name.size();) {
            const auto c = static_cast<unsigned char>(name[i]);
            char code[8];
            std::snprintf(code, sizeof code, "0x%02X", c);
            if (is_control(c))
                return fail_ptr(at + i, "joint name '" + std::string(name) + "' contains the control byte " + code);
            if (c == '{' || c == '}')
                return fail_ptr(at + i, "joint name '" + std::string(name) + "' contains '{' or '}'");
            const std::size_t n = utf8_length(name, i);
            if (n == 0)
                return fail_ptr(at + i, "joint name '" + std::string(name) + "' is not valid UTF-8 (byte " + code + ")");
            i += n;
        }
        return {};
    }

    static bool parse_double(std::string_view w, double& v) noexcept {
        const char* b = w.data();
        const char* e = w.data() + w.size();
        if (b < e && *b == '+') ++b;
        if (b == e) return false;
        const auto r = std::from_chars(b, e, v);
        if (r.ec == std::errc::result_out_of_range) {
            v = HUGE_VAL;
            return r.ptr == e;
        }
        return r.ec == std::errc() && r.ptr == e;
    }

    static bool parse_channel(std::string_view w, channel_type& c) noexcept {
        if (w.size() != 9) return false;
        const char axis = static_cast<char>(w[0] | 0x20);
        if (axis < 'x' || axis > 'z') return false;
        std::string rest(w.substr(1));
        for (char& ch : rest) ch = static_cast<char>(ch | 0x20);
        const int a = axis - 'x';
        if (rest == "position")
            c = static_cast<channel_type>(a);
        else if (rest == "rotation")
            c = static_cast<channel_type>(3 + a);
        else
            return false;
        return true;
    }

    result<Eigen::Vector3d> parse_offset() {
        Eigen::Vector3d o;
        for (int i = 0; i < 3; ++i) {
            const std::string_view w = word();
            double v = 0;
            if (w.empty()) return fail_at(w, "truncated hierarchy: OFFSET needs 3 numbers");
            if (!parse_double(w, v)) return fail_at(w, "OFFSET value '" + std::string(w) + "' is not a number");
            if (!std::isfinite(v)) return fail_at(w, "OFFSET value '" + std::string(w) + "' is not finite");
            o[i] = v;
        }
        return o;
    }

    struct pending {
        std::string name;
        int parent = -1;
        int line = 0, col = 0;
        bool has_offset = false;
        Eigen::Vector3d offset = Eigen::Vector3d::Zero();
        std::vector<channel_type> channels;
        bool committed = false;
        int index = -1;
    };

    result<void> commit(skeleton& s, pending& p) {
        if (p.committed) return {};
        if (!p.has_offset)
            return make_error(error_code::parse_error, "joint '" + p.name + "' has no OFFSET", m_file, p.line, p.col);
        if (s.joint_count() >= m_opt.max_joints)
            return make_error(error_code::parse_error,
                              "more than " + std::to_string(m_opt.max_joints) + " joints", m_file, p.line, p.col);
        auto r = s.add_joint(p.name, p.parent, p.offset, p.channels);
        if (!r) return make_error(error_code::parse_error, r.err().message, m_file, p.line, p.col);
        p.committed = true;
        p.index = *r;
        return {};
    }

    // Iterative: `stack` holds the open joints; no recursion a file could overflow.
    result<void> parse_hierarchy(skeleton& s) {
        std::vector<pending> stack;
        int roots = 0;
        for (;;) {
            // Peek: at top level the next word must be ROOT or MOTION.
            if (stack.empty()) {
                skip_space();
                const char* save = m_p;
                const int save_line = m_line;
                const char* save_ls = m_line_start;
                const std::string_view w = word();
                if (w == "ROOT") {
                    if (auto r = open_joint(stack, -1); !r) return r;
                    ++roots;
                    continue;
                }
                if (roots == 0) {
                    if (w.empty()) return fail_at(w, "truncated hierarchy: expected 'ROOT'");
                    return fail_at(w, "expected 'ROOT', got '" + std::string(w) + "'");
                }
                m_p = save;  // MOTION (or junk) is checked by the caller
                m_line = save_line;
                m_line_start = save_ls;
                return {};
            }
            pending& top = stack.back();
            const std::string_view w = word();
            if (w.empty()) return fail_at(w, "truncated hierarchy: '}' expected to close joint '" + top.name + "'");
            if (w == "OFFSET") {
                if (top.committed) return fail_at(w, "OFFSET after a child of joint '" + top.name + "'");
                if (top.has_offset) return fail_at(w, "second OFFSET in joint '" + top.name + "'");
                auto o = parse_offset();
                if (!o) return o.err();
                top.offset = *o;
                top.has_offset = true;
            } else if (w == "CHANNELS") {
                if (top.committed) return fail_at(w, "CHANNELS after a child of joint '" + top.name + "'");
                if (!top.channels.empty()) return fail_at(w, "second CHANNELS in joint '" + top.name + "'");
                const std::string_view nw = word();
                int n = -1;
                const auto r = std::from_chars(nw.data(), nw.data() + nw.size(), n);
                if (nw.empty()) return fail_at(nw, "truncated hierarchy: CHANNELS needs a count");
                if (r.ec != std::errc() || r.ptr != nw.data() + nw.size() || n < 0 || n > 6)
                    return fail_at(nw, "channel count '" + std::string(nw) + "' is not an integer in 0..6");
                for (int i = 0; i < n; ++i) {
                    const std::string_view cw = word();
                    channel_type c{};
                    if (cw.empty()) return fail_at(cw, "truncated hierarchy: CHANNELS lists fewer names than its count");
                    if (cw == "End" || cw == "JOINT" || cw == "OFFSET" || cw == "CHANNELS" || cw == "}" ||
                        cw == "{" || cw == "MOTION" || cw == "ROOT")
                        return fail_at(cw, "CHANNELS " + std::to_string(n) + " of joint '" + top.name +
                                               "' lists only " + std::to_string(i) + " channel names");
                    if (!parse_channel(cw, c))
                        return fail_at(cw, "unknown channel '" + std::string(cw) + "' (CHANNELS " + std::to_string(n) +
                                               " of joint '" + top.name + "', name " + std::to_string(i + 1) + ")");
                    if (std::find(top.channels.begin(), top.channels.end(), c) != top.channels.end())
                        return fail_at(cw, "channel '" + std::string(cw) + "' listed twice in joint '" + top.name + "'");
                    top.channels.push_back(c);
                }
            } else if (w == "JOINT") {
                if (auto r = commit(s, top); !r) return r;
                if (auto r = open_joint(stack, top.index); !r) return r;
            } else if (w == "End") {
                if (auto r = commit(s, top); !r) return r;
                const std::string_view sw = word();
                if (sw != "Site") return fail_at(sw, "expected 'Site' after 'End'");
                const std::string_view b = word();
                if (b != "{") return fail_at(b, "expected '{' after 'End Site'");
                const std::string_view ow = word();
                if (ow != "OFFSET") return fail_at(ow, "expected OFFSET in End Site");
                auto o = parse_offset();
                if (!o) return o.err();
                const std::string_view cb = word();
                if (cb != "}") return fail_at(cb, cb.empty() ? "truncated hierarchy: '}' expected to close End Site"
                                                             : "expected '}' to close End Site");
                if (!s.has_end_site(top.index)) s.set_end_site(top.index, *o);
            } else if (w == "}") {
                if (auto r = commit(s, top); !r) return r;
                stack.pop_back();
            } else {
                return fail_at(w, "unexpected '" + std::string(w) + "' in joint '" + top.name + "'");
            }
        }
    }

    result<void> open_joint(std::vector<pending>& stack, int parent) {
        if (static_cast<int>(stack.size()) >= m_opt.max_depth)
            return fail_ptr(m_word_ptr, "joints nested deeper than " + std::to_string(m_opt.max_depth) +
                             " (bvh_read_options::max_depth)");
        pending p;
        std::string_view name = rest_of_line();
        p.line = m_line;
        p.col = column(m_word_ptr);
        bool brace = false;
        if (!name.empty() && name.back() == '{') {  // "JOINT Name {" on one line
            brace = true;
            name.remove_suffix(1);
            while (!name.empty() && is_space(name.back())) name.remove_suffix(1);
        }
        if (name.empty()) return fail_ptr(m_word_ptr, "joint without a name");
        // A name with braces could not be written back unambiguously ("JOINT a {" opens the block); control bytes
        // and broken UTF-8 would reach every output that prints names (BVH, JSON, SVG).
        if (auto r = check_name(name, m_word_ptr); !r) return r;
        p.name = std::string(name);
        p.parent = parent;
        if (!brace) {
            const std::string_view b = word();
            if (b != "{")
                return fail_at(b, b.empty() ? "truncated hierarchy: expected '{' after joint '" + p.name + "'"
                                            : "expected '{' after joint '" + p.name + "'");
        }
        stack.push_back(std::move(p));
        return {};
    }

    // Largest extent of the rest pose (offsets only), file units.
    static double rest_extent(const skeleton& s) {
        const int n = s.joint_count();
        std::vector<Eigen::Vector3d> pos(static_cast<std::size_t>(n));
        Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = Eigen::Vector3d::Constant(-1e300);
        for (int j = 0; j < n; ++j) {
            const int p = s.parent(j);
            pos[static_cast<std::size_t>(j)] = (p < 0 ? Eigen::Vector3d::Zero() : pos[static_cast<std::size_t>(p)]) + s.offset(j);
            lo = lo.cwiseMin(pos[static_cast<std::size_t>(j)]);
            hi = hi.cwiseMax(pos[static_cast<std::size_t>(j)]);
            if (s.has_end_site(j)) {
                const Eigen::Vector3d e = pos[static_cast<std::size_t>(j)] + s.end_site(j);
                lo = lo.cwiseMin(e);
                hi = hi.cwiseMax(e);
            }
        }
        return n == 0 ? 0.0 : (hi - lo).maxCoeff();
    }

    const char* m_p;
    const char* m_end;
    const char* m_line_start;
    const char* m_word_ptr = nullptr;
    int m_line = 1;
    bvh_read_options m_opt;
    std::string m_file;
};

}  // namespace detail

// Parses BVH text. `file_name` is only used in error messages.
inline result<motion_clip> read_bvh(std::string_view text, const bvh_read_options& options = {},
                                    const std::string& file_name = {}, bvh_read_report* report = nullptr) {
    detail::bvh_parser p(text, options, file_name);
    return p.run(report);
}

// Reads a whole file into a string.
inline result<std::string> read_text_file(const std::string& path) {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) return make_error(error_code::io_error, "cannot open file for reading", path);
    std::string data;
    char buf[1 << 16];
    std::size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) data.append(buf, n);
    const bool bad = std::ferror(f) != 0;
    std::fclose(f);
    if (bad) return make_error(error_code::io_error, "read error", path);
    return data;
}

inline result<motion_clip> read_bvh_file(const std::string& path, const bvh_read_options& options = {},
                                         bvh_read_report* report = nullptr) {
    auto text = read_text_file(path);
    if (!text) return text.err();
    return read_bvh(*text, options, path, report);
}

struct bvh_write_options {
    int significant_digits = 10;  // printf %.Ng for offsets and values (1..17)
    const char* line_end = "\n";
};

namespace detail {
inline void bvh_append_number(std::string& out, double v, int digits) {
    char buf[48];
    if (v == 0) v = 0;  // no "-0"
    const int n = std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    out.append(buf, static_cast<std::size_t>(n > 0 ? n : 0));
}

// What write_bvh and bvh_stream_writer share: the header text and the layout of one frame line.
class bvh_layout {
public:
    bvh_layout(const skeleton& s, const bvh_write_options& options)
        : m_s(&s), m_digits(std::min(std::max(options.significant_digits, 1), 17)),
          m_inv_scale(s.unit_scale() > 0 ? 1.0 / s.unit_scale() : 1.0), m_nl(options.line_end) {}

    // HIERARCHY ... "Frame Time:" line. Joints depth-first in index order; also fixes the frame-line order.
    void append_header(std::string& out, std::size_t frame_count, double frame_time) {
        const skeleton& s = *m_s;
        const int n = s.joint_count();
        std::vector<std::vector<int>> children(static_cast<std::size_t>(n));
        for (int j = 0; j < n; ++j)
            if (s.parent(j) >= 0) children[static_cast<std::size_t>(s.parent(j))].push_back(j);
        out += "HIERARCHY" + m_nl;
        m_order.clear();
        m_order.reserve(static_cast<std::size_t>(n));
        // Explicit stack of (joint, next child index); no recursion.
        std::vector<std::pair<int, std::size_t>> stack;
        auto indent = [&](std::size_t depth) { out.append(depth, '\t'); };
        auto offset_line = [&](const Eigen::Vector3d& o, std::size_t depth) {
            indent(depth);
            out += "OFFSET";
            for (int i = 0; i < 3; ++i) {
                out += ' ';
                bvh_append_number(out, o[i] * m_inv_scale, m_digits);
            }
            out += m_nl;
        };
        auto open = [&](int j) {
            const std::size_t depth = stack.size();
            indent(depth);
            out += (s.parent(j) < 0 ? "ROOT " : "JOINT ") + s.name(j) + m_nl;
            indent(depth);
            out += "{" + m_nl;
            offset_line(s.offset(j), depth + 1);
            if (s.channel_count(j) > 0) {
                indent(depth + 1);
                out += "CHANNELS " + std::to_string(s.channel_count(j));
                for (channel_type c : s.channels(j)) out += std::string(" ") + to_string(c);
                out += m_nl;
            }
            m_order.push_back(j);
            stack.emplace_back(j, 0);
        };
        for (int r = 0; r < n; ++r) {
            if (s.parent(r) >= 0) continue;
            open(r);
            while (!stack.empty()) {
                auto& top = stack.back();
                const auto& ch = children[static_cast<std::size_t>(top.first)];
                if (top.second < ch.size()) {
                    open(ch[top.second++]);
                    continue;
                }
                const int j = top.first;
                const std::size_t depth = stack.size() - 1;
                if (s.has_end_site(j)) {
                    indent(depth + 1);
                    out += "End Site" + m_nl;
                    indent(depth + 1);
                    out += "{" + m_nl;
                    offset_line(s.end_site(j), depth + 2);
                    indent(depth + 1);
                    out += "}" + m_nl;
                }
                indent(depth);
                out += "}" + m_nl;
                stack.pop_back();
            }
        }
        out += "MOTION" + m_nl;
        out += "Frames: " + std::to_string(frame_count) + m_nl;
        out += "Frame Time: ";
        bvh_append_number(out, frame_time, 10);
        out += m_nl;
    }

    // One frame line from a row of skeleton DOFs (metres, radians; converted to double before printing). Appends
    // to `out` without allocating once `out` has held a line this long. append_header must have run.
    template <class Value>
    void append_frame(std::string& out, span<const Value> row) const {
        const skeleton& s = *m_s;
        constexpr double to_deg = 180.0 / 3.14159265358979323846264338327950288;
        bool first = true;
        for (int j : m_order) {
            const auto ch = s.channels(j);
            for (std::size_t i = 0; i < ch.size(); ++i) {
                if (!first) out += ' ';
                first = false;
                const double v = static_cast<double>(row[static_cast<std::size_t>(s.first_dof(j)) + i]);
                bvh_append_number(out, is_position(ch[i]) ? v * m_inv_scale : v * to_deg, m_digits);
            }
        }
        out += m_nl;
    }

private:
    const skeleton* m_s;
    int m_digits;
    double m_inv_scale;
    std::string m_nl;
    std::vector<int> m_order;  // DFS joint order = order of the channels in each frame line
};
}  // namespace detail

// Writes the clip as BVH text (file units = skeleton.unit_scale(), degrees). Joints are written depth-first in index
// order (for a clip read from a file that is the file's order), frames with one line each.
inline std::string write_bvh(const motion_clip& clip, const bvh_write_options& options = {}) {
    detail::bvh_layout layout(clip.skeleton, options);
    std::string out;
    layout.append_header(out, clip.frame_count(), clip.frame_time);
    for (std::size_t f = 0; f < clip.frame_count(); ++f) layout.append_frame(out, clip.frame(f));
    return out;
}

// Writes the clip to `path` all or nothing (io/output_file.hpp).
inline result<void> write_bvh_file(const std::string& path, const motion_clip& clip,
                                   const bvh_write_options& options = {}) {
    return write_file_atomically(path, write_bvh(clip, options));
}

// BVH written frame by frame to a file, in memory bounded by one frame line (for recordings too long to hold):
// open() writes the header, with the frame count given up front; write_frame() appends one line; finish() checks
// that exactly that many frames came and renames the temporary file to `path` (io/output_file.hpp: nothing is
// left under `path` on any error). The bytes are those write_bvh gives for the same skeleton, frame time and rows.
// The skeleton must outlive the writer.
class bvh_stream_writer {
public:
    result<void> open(const std::string& path, const skeleton& s, std::size_t frame_count, double frame_time,
                      const bvh_write_options& options = {}) {
        if (s.dof_count() <= 0)
            return make_error(error_code::invalid_argument, "cannot write BVH: the skeleton has no channels", path);
        if (!(frame_time > 0) || !std::isfinite(frame_time))
            return make_error(error_code::invalid_argument, "cannot write BVH: frame time must be finite and > 0", path);
        if (auto r = m_file.open(path); !r) return r;
        m_layout.emplace(s, options);
        m_dofs = static_cast<std::size_t>(s.dof_count());
        m_declared = frame_count;
        m_written = 0;
        m_line.clear();
        m_layout->append_header(m_line, frame_count, frame_time);
        m_file.write(m_line);
        return {};
    }

    // One frame: `row` holds the skeleton's DOFs (metres, radians). Frames past the declared count are an error.
    template <class Value>
    result<void> write_frame(span<const Value> row) {
        if (!m_file.is_open()) return make_error(error_code::io_error, "BVH stream is not open");
        if (row.size() != m_dofs) return fail("frame row has " + std::to_string(row.size()) + " values, the skeleton " +
                                              std::to_string(m_dofs) + " DOFs");
        if (m_written == m_declared) return fail("more frames than the " + std::to_string(m_declared) + " declared");
        m_line.clear();
        m_layout->append_frame(m_line, row);
        m_file.write(m_line);
        ++m_written;
        return {};
    }

    result<void> finish() {
        if (!m_file.is_open()) return make_error(error_code::io_error, "BVH stream is not open");
        if (m_written != m_declared)
            return fail(std::to_string(m_written) + " frames written, " + std::to_string(m_declared) + " declared");
        return m_file.commit();
    }

    std::size_t frames_written() const noexcept { return m_written; }
    // Bytes this writer holds beyond its fixed members (the reused line buffer), for tests of the memory bound.
    std::size_t buffer_capacity() const noexcept { return m_line.capacity(); }

private:
    error fail(const std::string& why) {
        error e = make_error(error_code::invalid_argument, "BVH stream: " + why + "; nothing written", m_file.path());
        m_file.discard();
        return e;
    }
    output_file m_file;
    std::optional<detail::bvh_layout> m_layout;
    std::size_t m_dofs = 0, m_declared = 0, m_written = 0;
    std::string m_line;
};

}  // namespace loco

#endif
