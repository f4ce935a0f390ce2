// Writers for synthesized motion (io/recording.hpp): BVH (the library's skeleton and joint names, the
// recording's frame rate, root motion mapped back to the file's axes), a per-frame CSV trace, and an SVG with a top
// view (ground trajectories, footprints, stick figures at regular intervals, walls) above a side view (stick figures in
// the x-z plane). Offline: allocates, returns loco::result. Files are written all or nothing (io/output_file.hpp).
// A walk too long to record is streamed instead: step_frame (io/recording.hpp) into recording_stream_writer, which
// writes the BVH and the trace frame by frame, byte for byte what the in-memory writers give, in memory bounded by
// one frame.
//
// Trace CSV: a header row, then one row per frame:
//   t,phase,x,y,theta,v,omega,v_lateral,clamped,v_forward,period,status,cell,sample0,weight0,...,sample3,weight3
//   t (s), phase in [0, 1), x, y (m), theta (rad) the moving frame of eq. (2); v, omega, v_lateral the input after the
//   input filter (v = v_f in a signed_forward space); clamped 1 when the input was outside the hull (0 otherwise);
//   v_forward the forward speed integrated; period T_d (s); status inside/clamped/rejected; cell the control-space cell;
//   then four (sample, weight) pairs, sample -1 and weight 0 for unused slots.
#ifndef LOCO_IO_MOTION_OUTPUT_HPP
#define LOCO_IO_MOTION_OUTPUT_HPP

#include <loco/core/result.hpp>
#include <loco/io/bvh.hpp>
#include <loco/io/output_file.hpp>
#include <loco/io/svg.hpp>
#include <loco/runtime/motion_library.hpp>
#include <loco/io/recording.hpp>
#include <loco/skeleton/kinematics.hpp>
#include <loco/skeleton/semantic.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace loco {

namespace detail {
// The library's full hierarchy, checked against a recording's row width (BVH output needs joint offsets).
template <class Scalar>
result<const skeleton*> bvh_skeleton_of(const motion_library<Scalar>& lib, std::size_t dofs) {
    const skeleton& h = lib.skeleton().hierarchy;
    if (h.joint_count() == 0)
        return make_error(error_code::unsupported,
                          "the library has no skeleton hierarchy (only joint names), so BVH cannot be written; rebuild "
                          "or re-save it with a loco that stores the hierarchy");
    if (static_cast<std::size_t>(h.dof_count()) != dofs)
        return make_error(error_code::mismatch, "recording and library skeleton have different DOF counts");
    return &h;
}
}  // namespace detail

// The recording as a motion_clip on the library's skeleton (needs the library's hierarchy).
template <class Scalar>
result<motion_clip> recording_to_clip(const motion_recording<Scalar>& rec, const motion_library<Scalar>& lib) {
    auto h = detail::bvh_skeleton_of(lib, rec.dofs);
    if (!h) return h.err();
    motion_clip c;
    c.skeleton = **h;
    c.frame_time = rec.frame_time;
    c.frames.resize(rec.channels.size());
    for (std::size_t i = 0; i < rec.channels.size(); ++i) c.frames[i] = static_cast<double>(rec.channels[i]);
    return c;
}

// Writes the recording as BVH, frame by frame (bvh_stream_writer: no copy of the recording; the bytes are
// write_bvh(recording_to_clip(rec, lib))). All or nothing: `path` is only replaced when everything was written.
template <class Scalar>
status_result write_recording_bvh(const std::string& path, const motion_recording<Scalar>& rec, const motion_library<Scalar>& lib) {
    auto h = detail::bvh_skeleton_of(lib, rec.dofs);
    if (!h) {
        error e = h.err();
        e.file = path;
        return e;
    }
    bvh_stream_writer w;
    if (auto r = w.open(path, **h, rec.frame_count(), rec.frame_time); !r) return r;
    for (std::size_t f = 0; f < rec.frame_count(); ++f)
        if (auto r = w.write_frame(rec.row(f)); !r) return r;
    return w.finish();
}

namespace detail {
inline void trace_append_number(std::string& out, double v) {
    char b[40];
    const int n = std::snprintf(b, sizeof b, "%.9g", v);
    out.append(b, static_cast<std::size_t>(n > 0 ? n : 0));
}
inline void trace_append_int(std::string& out, long v) {
    char b[24];
    const int n = std::snprintf(b, sizeof b, "%ld", v);
    out.append(b, static_cast<std::size_t>(n > 0 ? n : 0));
}
}  // namespace detail

inline std::string trace_number(double v) {
    std::string s;
    detail::trace_append_number(s, v);
    return s;
}

// The trace's header row (with its newline).
inline std::string trace_csv_header() {
    std::string s = "t,phase,x,y,theta,v,omega,v_lateral,clamped,v_forward,period,status,cell";
    for (int i = 0; i < 4; ++i) s += ",sample" + std::to_string(i) + ",weight" + std::to_string(i);
    return s + "\n";
}

// Appends one frame's trace row (with its newline). No allocation once `out` has held a row this long.
template <class Scalar>
void append_trace_row(std::string& out, const recorded_frame<Scalar>& f) {
    const auto& r = f.report;
    auto num = [&](auto x) {
        detail::trace_append_number(out, static_cast<double>(x));
        out += ',';
    };
    num(f.t);
    num(r.phase);
    num(f.ground.x);
    num(f.ground.y);
    num(f.ground.theta);
    num(r.filtered[0]);
    num(r.filtered[1]);
    num(r.filtered[2]);
    out += r.status == locate_status::clamped ? "1," : "0,";
    num(r.v_forward);
    num(r.period);
    out += to_string(r.status);
    out += ',';
    detail::trace_append_int(out, r.cell);
    for (int i = 0; i < 4; ++i) {
        const bool used = i < r.blend.count;
        out += ',';
        detail::trace_append_int(out, used ? r.blend.samples[static_cast<std::size_t>(i)] : -1);
        out += ',';
        detail::trace_append_number(out, static_cast<double>(used ? r.blend.weights[static_cast<std::size_t>(i)] : Scalar(0)));
    }
    out += '\n';
}

template <class Scalar>
std::string trace_csv(const motion_recording<Scalar>& rec) {
    std::string s = trace_csv_header();
    for (const auto& f : rec.frames) append_trace_row(s, f);
    return s;
}

// The CSV trace written row by row to a file, in memory bounded by one row; all or nothing like
// bvh_stream_writer (finish() renames the temporary file to `path`). The bytes are trace_csv's for the same frames.
class trace_csv_stream_writer {
public:
    result<void> open(const std::string& path) {
        if (auto r = m_file.open(path); !r) return r;
        m_file.write(trace_csv_header());
        return {};
    }
    template <class Scalar>
    void write_frame(const recorded_frame<Scalar>& f) {
        m_line.clear();
        append_trace_row(m_line, f);
        m_file.write(m_line);
    }
    result<void> finish() { return m_file.commit(); }
    std::size_t buffer_capacity() const noexcept { return m_line.capacity(); }

private:
    output_file m_file;
    std::string m_line;
};

// Writes `text` to `path` all or nothing (io/output_file.hpp).
inline status_result write_text_file(const std::string& path, const std::string& text) {
    return write_file_atomically(path, text);
}

template <class Scalar>
status_result write_trace_csv(const std::string& path, const motion_recording<Scalar>& rec) {
    trace_csv_stream_writer w;
    if (auto r = w.open(path); !r) return r;
    for (const auto& f : rec.frames) w.write_frame(f);
    return w.finish();
}

// BVH and CSV trace of a walk written while it is synthesized, frame by frame, in memory bounded by one frame (for
// walks too long to record): the outputs of write_recording_bvh and write_trace_csv for the same frames, byte for
// byte. Either path may be empty (that output is not written). The frame count is given up front (the BVH header
// holds it). Until finish(), nothing exists under either name, and an error or an abandoned writer leaves nothing;
// finish() renames the BVH, then the trace, into place. The library must outlive the writer.
template <class Scalar>
class recording_stream_writer {
public:
    result<void> open(const motion_library<Scalar>& lib, std::size_t frame_count, double frame_time,
                      const std::string& bvh_path, const std::string& trace_path) {
        m_dofs = lib.dof_count();
        m_bvh_on = !bvh_path.empty();
        m_trace_on = !trace_path.empty();
        if (m_bvh_on) {
            auto h = detail::bvh_skeleton_of(lib, m_dofs);
            if (!h) {
                error e = h.err();
                e.file = bvh_path;
                return e;
            }
            if (auto r = m_bvh.open(bvh_path, **h, frame_count, frame_time); !r) return r;
        }
        if (m_trace_on)
            if (auto r = m_trace.open(trace_path); !r) return r;
        return {};
    }
    // `row`: the frame's complete skeleton DOF row (what record_step stores in motion_recording::channels).
    result<void> write_frame(const recorded_frame<Scalar>& f, span<const Scalar> row) {
        if (m_bvh_on)
            if (auto r = m_bvh.write_frame(row); !r) return r;
        if (m_trace_on) m_trace.write_frame(f);
        return {};
    }
    result<void> finish() {
        if (m_bvh_on)
            if (auto r = m_bvh.finish(); !r) return r;
        if (m_trace_on)
            if (auto r = m_trace.finish(); !r) return r;
        return {};
    }
    std::size_t buffer_capacity() const noexcept { return m_bvh.buffer_capacity() + m_trace.buffer_capacity(); }

private:
    bvh_stream_writer m_bvh;
    trace_csv_stream_writer m_trace;
    std::size_t m_dofs = 0;
    bool m_bvh_on = false, m_trace_on = false;
};

struct motion_svg_options {
    std::string title;
    double stick_interval = 1.0;  // s between stick figures
    // Wall segments (x0, y0, x1, y1) in metres, drawn in the top view.
    std::vector<std::array<double, 4>> walls;
    std::vector<std::string> colors{"#1f77b4", "#d62728", "#2ca02c", "#9467bd"};
};

namespace detail {
// World joint positions of one recorded frame; empty without a hierarchy.
template <class Scalar>
std::vector<Eigen::Vector3d> frame_joints(const motion_recording<Scalar>& rec, const skeleton& h, std::size_t f) {
    std::vector<Eigen::Vector3d> p;
    if (h.joint_count() == 0) return p;
    std::vector<double> row(rec.dofs);
    for (std::size_t d = 0; d < rec.dofs; ++d) row[d] = static_cast<double>(rec.row(f)[d]);
    std::vector<Eigen::Isometry3d> w(static_cast<std::size_t>(h.joint_count()));
    if (!forward_kinematics<double>(h, span<const double>(row), span<Eigen::Isometry3d>(w))) return p;
    for (const auto& t : w) p.push_back(t.translation());
    return p;
}
}  // namespace detail

// Top view (ground trajectories, footprints where a foot starts a stance, stick figures) over a side view (x-z).
template <class Scalar>
std::string motion_svg(const std::vector<const motion_recording<Scalar>*>& recs, const motion_library<Scalar>& lib,
                       const motion_svg_options& opt = {}) {
    const skeleton& h = lib.skeleton().hierarchy;
    const semantic_map sem = h.joint_count() > 0 ? auto_semantic_map(h) : semantic_map{};
    const bool feet = sem[semantic_role::left_ankle].assigned() && sem[semantic_role::right_ankle].assigned();
    // Bounds over trajectories and walls.
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300, z1 = 0.5;
    auto grow = [&](double x, double y) {
        x0 = std::min(x0, x); x1 = std::max(x1, x); y0 = std::min(y0, y); y1 = std::max(y1, y);
    };
    for (const auto* r : recs)
        for (const auto& f : r->frames) {
            grow(static_cast<double>(f.ground.x), static_cast<double>(f.ground.y));
            z1 = std::max(z1, static_cast<double>(f.root.position.z()) * 2.2);
        }
    for (const auto& w : opt.walls) {
        grow(w[0], w[1]);
        grow(w[2], w[3]);
    }
    if (!(x1 >= x0)) { x0 = y0 = -1; x1 = y1 = 1; }
    x0 -= 1; y0 -= 1; x1 += 1; y1 += 1;
    svg::canvas top(x0, y0, x1, y1, 1000);
    top.grid(1.0);
    svg::style wall;
    wall.stroke = "#555";
    wall.stroke_width = 3;
    for (const auto& w : opt.walls) top.line(w[0], w[1], w[2], w[3], wall);
    svg::canvas side(x0, -0.2, x1, z1, 1000);
    side.grid(0.5);
    svg::style ground;
    ground.stroke = "#888";
    side.line(x0, 0, x1, 0, ground);
    for (std::size_t k = 0; k < recs.size(); ++k) {
        const auto& rec = *recs[k];
        const std::string col = opt.colors[k % opt.colors.size()];
        svg::style path;
        path.stroke = col;
        path.stroke_width = 1.5;
        std::vector<std::pair<double, double>> pts;
        for (const auto& f : rec.frames) pts.push_back({static_cast<double>(f.ground.x), static_cast<double>(f.ground.y)});
        top.polyline(pts, path);
        if (!rec.frames.empty()) {
            top.text(pts.front().first, pts.front().second + 0.25, rec.name + " start", 12, col);
        }
        // Footprints: at frames where the dominant sample's contact interval for a foot begins.
        std::array<bool, 2> was{{true, true}};
        double next_stick = 0;
        svg::style stick;
        stick.stroke = col;
        stick.stroke_width = 1.2;
        stick.opacity = 0.8;
        svg::style foot;
        foot.stroke = col;
        foot.fill = col;
        foot.opacity = 0.45;
        for (std::size_t fi = 0; fi < rec.frames.size(); ++fi) {
            const auto& f = rec.frames[fi];
            const bool want_stick = f.t + 1e-9 >= next_stick;
            int dom = -1;
            Scalar best = -1;
            for (int i = 0; i < f.report.blend.count; ++i)
                if (f.report.blend.weights[static_cast<std::size_t>(i)] > best) {
                    best = f.report.blend.weights[static_cast<std::size_t>(i)];
                    dom = f.report.blend.samples[static_cast<std::size_t>(i)];
                }
            std::array<bool, 2> now{{false, false}};
            if (dom >= 0)
                for (int side_i = 0; side_i < 2; ++side_i)
                    for (const auto& iv : lib.sample(static_cast<std::size_t>(dom)).contacts[static_cast<std::size_t>(side_i)])
                        now[static_cast<std::size_t>(side_i)] = now[static_cast<std::size_t>(side_i)] || iv.contains(f.report.registered_phase);
            const bool new_contact = (now[0] && !was[0]) || (now[1] && !was[1]);
            if (!(want_stick || (feet && new_contact))) {
                was = now;
                continue;
            }
            const auto joints = detail::frame_joints(rec, h, fi);
            if (feet && !joints.empty())
                for (int s = 0; s < 2; ++s) {
                    if (!(now[static_cast<std::size_t>(s)] && !was[static_cast<std::size_t>(s)])) continue;
                    const int a = sem.joint(s == 0 ? semantic_role::left_ankle : semantic_role::right_ankle);
                    const Eigen::Vector3d p = joints[static_cast<std::size_t>(a)];
                    const double th = static_cast<double>(f.ground.theta), c = std::cos(th), sn = std::sin(th);
                    std::vector<std::pair<double, double>> poly;
                    for (const auto& q : {std::array<double, 2>{{-0.06, -0.04}}, {{0.16, -0.04}}, {{0.16, 0.04}}, {{-0.06, 0.04}}})
                        poly.push_back({p.x() + c * q[0] - sn * q[1], p.y() + sn * q[0] + c * q[1]});
                    top.polygon(poly, foot);
                }
            was = now;
            if (want_stick) {
                next_stick += opt.stick_interval;
                for (std::size_t j = 0; j < joints.size(); ++j) {
                    const int p = h.parent(static_cast<int>(j));
                    // No bone into the pelvis from the carriers above it (joints before the pelvis), which stay at
                    // their rest place (motion_library.hpp).
                    if (p < 0 || static_cast<int>(j) <= lib.data().root_joint) continue;
                    const auto& a = joints[static_cast<std::size_t>(p)];
                    const auto& b = joints[j];
                    top.line(a.x(), a.y(), b.x(), b.y(), stick);
                    side.line(a.x(), a.z(), b.x(), b.z(), stick);
                }
                if (joints.empty()) {
                    top.circle(static_cast<double>(f.root.position.x()), static_cast<double>(f.root.position.y()), 3, stick);
                    side.line(static_cast<double>(f.root.position.x()), 0, static_cast<double>(f.root.position.x()),
                              static_cast<double>(f.root.position.z()), stick);
                }
            }
        }
    }
    top.page_text(10, 20, (opt.title.empty() ? std::string("loco") : opt.title) + " - top view (x, y), 1 m grid");
    side.page_text(10, 20, "side view (x, z), 0.5 m grid");
    auto inner = [](const std::string& s, double y) {
        std::string t = s;
        t.replace(0, 4, "<svg x=\"0\" y=\"" + svg::canvas::num(y) + "\"");
        return t;
    };
    const double w = std::max(top.width(), side.width()), hgt = top.height() + side.height();
    return "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + svg::canvas::num(w) + "\" height=\"" + svg::canvas::num(hgt) +
           "\" viewBox=\"0 0 " + svg::canvas::num(w) + " " + svg::canvas::num(hgt) + "\">\n" + inner(top.str(), 0) +
           inner(side.str(), top.height()) + "</svg>\n";
}

template <class Scalar>
status_result write_motion_svg(const std::string& path, const std::vector<const motion_recording<Scalar>*>& recs,
                               const motion_library<Scalar>& lib, const motion_svg_options& opt = {}) {
    return write_text_file(path, motion_svg(recs, lib, opt));
}

}  // namespace loco

#endif
