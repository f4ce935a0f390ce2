// Writers for synthesized motion (io/recording.hpp): BVH (the library's skeleton and joint names, the
// recording's frame rate, root motion mapped back to the file's axes), a per-frame CSV trace, and an SVG with a top
// view (ground trajectories, footprints, stick figures at regular intervals, walls) above a side view (stick figures in
// the x-z plane). Offline: allocates, returns loco::result.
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
#include <loco/io/svg.hpp>
#include <loco/runtime/motion_library.hpp>
#include <loco/io/recording.hpp>
#include <loco/skeleton/kinematics.hpp>
#include <loco/skeleton/semantic.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

namespace loco {

// The recording as a motion_clip on the library's skeleton (needs the library's hierarchy).
template <class Scalar>
result<motion_clip> recording_to_clip(const motion_recording<Scalar>& rec, const motion_library<Scalar>& lib) {
    const skeleton& h = lib.skeleton().hierarchy;
    if (h.joint_count() == 0)
        return make_error(error_code::unsupported,
                          "the library has no skeleton hierarchy (only joint names), so BVH cannot be written; rebuild "
                          "or re-save it with a loco that stores the hierarchy");
    if (static_cast<std::size_t>(h.dof_count()) != rec.dofs)
        return make_error(error_code::mismatch, "recording and library skeleton have different DOF counts");
    motion_clip c;
    c.skeleton = h;
    c.frame_time = rec.frame_time;
    c.frames.resize(rec.channels.size());
    for (std::size_t i = 0; i < rec.channels.size(); ++i) c.frames[i] = static_cast<double>(rec.channels[i]);
    return c;
}

template <class Scalar>
status_result write_recording_bvh(const std::string& path, const motion_recording<Scalar>& rec, const motion_library<Scalar>& lib) {
    auto c = recording_to_clip(rec, lib);
    if (!c) {
        error e = c.err();
        e.file = path;
        return e;
    }
    return write_bvh_file(path, c.value());
}

inline std::string trace_number(double v) {
    char b[40];
    std::snprintf(b, sizeof b, "%.9g", v);
    return b;
}

template <class Scalar>
std::string trace_csv(const motion_recording<Scalar>& rec) {
    std::string s = "t,phase,x,y,theta,v,omega,v_lateral,clamped,v_forward,period,status,cell";
    for (int i = 0; i < 4; ++i) s += ",sample" + std::to_string(i) + ",weight" + std::to_string(i);
    s += "\n";
    for (const auto& f : rec.frames) {
        const auto& r = f.report;
        auto n = [](auto x) { return trace_number(static_cast<double>(x)); };
        s += n(f.t) + "," + n(r.phase) + "," + n(f.ground.x) + "," + n(f.ground.y) + "," + n(f.ground.theta) + "," +
             n(r.filtered[0]) + "," + n(r.filtered[1]) + "," + n(r.filtered[2]) + "," +
             (r.status == locate_status::clamped ? "1" : "0") + "," + n(r.v_forward) + "," + n(r.period) + "," +
             to_string(r.status) + "," + std::to_string(r.cell);
        for (int i = 0; i < 4; ++i) {
            const bool used = i < r.blend.count;
            s += "," + std::to_string(used ? r.blend.samples[static_cast<std::size_t>(i)] : -1) + "," +
                 n(used ? r.blend.weights[static_cast<std::size_t>(i)] : Scalar(0));
        }
        s += "\n";
    }
    return s;
}

inline status_result write_text_file(const std::string& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary);
    if (!out) return make_error(error_code::io_error, "cannot open '" + path + "' for writing");
    out << text;
    if (!out) return make_error(error_code::io_error, "error while writing '" + path + "'");
    return {};
}

template <class Scalar>
status_result write_trace_csv(const std::string& path, const motion_recording<Scalar>& rec) {
    return write_text_file(path, trace_csv(rec));
}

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
                        now[static_cast<std::size_t>(side_i)] = now[static_cast<std::size_t>(side_i)] || iv.contains(f.report.phase);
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
