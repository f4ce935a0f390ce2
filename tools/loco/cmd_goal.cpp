// `loco goal`: goal-directed locomotion (planning/goal.hpp) from one ground configuration to another, planned
// with the Mombaur-Truong-Laumond optimal-control model inside the library's velocity hull, then walked by the
// reactive controller that follows the plan (planning/path.hpp) and, at the end, a final feedback phase that brings
// the walker's moving frame onto the goal. Writes the animation (BVH), the per-frame trace (the format of
// `loco synth`) and a top view with the planned and the executed paths.
#include "cli.hpp"

#include <loco/core/angle.hpp>
#include <loco/io/gltf.hpp>
#include <loco/io/library_io.hpp>
#include <loco/io/motion_output.hpp>
#include <loco/io/svg.hpp>
#include <loco/planning/goal.hpp>
#include <loco/planning/goal_bounds.hpp>
#include <loco/planning/path.hpp>
#include <loco/runtime/control_space.hpp>
#include <loco/runtime/controller.hpp>
#include <loco/io/recording.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace {

namespace lp = loco::planning;

constexpr double k_position_goal = 0.02;               // m: the executed walk must end this close (issue 8)
constexpr double k_heading_goal = 2 * 3.14159265358979 / 180;  // rad
constexpr double k_position_settle = 0.004;             // m: the final phase stops once this close ...
constexpr double k_heading_settle = 0.2 * 3.14159265358979 / 180;  // rad: ... and this well aligned

struct goal_args {
    std::string library, out, svg, trace;
    double start[3] = {0, 0, 0}, goal[3] = {0, 0, 0};
    double fps = 60, settle_max = 15;
    int nodes = 60;
    bool filter = false;
};

// Top view: planned path (dashed) and executed moving frame (solid), heading ticks every 0.5 s, start and goal poses.
template <class Scalar>
loco::status_result write_goal_svg(const std::string& path, const lp::goal_plan<double>& plan,
                                   const loco::motion_recording<Scalar>& rec, const goal_args& a, double err_pos,
                                   double err_heading) {
    double x0 = std::min(a.start[0], a.goal[0]), x1 = std::max(a.start[0], a.goal[0]);
    double y0 = std::min(a.start[1], a.goal[1]), y1 = std::max(a.start[1], a.goal[1]);
    for (const auto& s : plan.nodes) {
        x0 = std::min(x0, s.x); x1 = std::max(x1, s.x); y0 = std::min(y0, s.y); y1 = std::max(y1, s.y);
    }
    auto d = [](Scalar v) { return static_cast<double>(v); };
    for (const auto& f : rec.frames) {
        x0 = std::min(x0, d(f.ground.x)); x1 = std::max(x1, d(f.ground.x));
        y0 = std::min(y0, d(f.ground.y)); y1 = std::max(y1, d(f.ground.y));
    }
    const double pad = 0.6 + 0.05 * std::max(x1 - x0, y1 - y0);
    loco::svg::canvas c(x0 - pad, y0 - pad, x1 + pad, y1 + pad, 900, 45);  // 45 px margin: room for two title lines
    c.grid(std::max(x1 - x0, y1 - y0) >= 4 ? 1.0 : 0.5);
    const double tick = 0.12 + 0.02 * std::max(x1 - x0, y1 - y0);
    auto pose_arrow = [&](double x, double y, double th, const std::string& col, double len, double w) {
        loco::svg::style s;
        s.stroke = col;
        s.stroke_width = w;
        const double ex = x + len * std::cos(th), ey = y + len * std::sin(th);
        c.line(x, y, ex, ey, s);
        const double h = 0.35 * len;
        c.line(ex, ey, ex - h * std::cos(th - 0.5), ey - h * std::sin(th - 0.5), s);
        c.line(ex, ey, ex - h * std::cos(th + 0.5), ey - h * std::sin(th + 0.5), s);
    };
    // executed pelvis (light), executed moving frame, planned path
    loco::svg::style pelvis;
    pelvis.stroke = "#f4a6a6";
    pelvis.stroke_width = 1;
    std::vector<std::pair<double, double>> pp, ex, pl;
    for (const auto& f : rec.frames) {
        pp.push_back({d(f.root.position.x()), d(f.root.position.y())});
        ex.push_back({d(f.ground.x), d(f.ground.y)});
    }
    for (const auto& s : plan.resample(0.02)) pl.push_back({s.x, s.y});
    c.polyline(pp, pelvis);
    loco::svg::style exs;
    exs.stroke = "#d62728";
    exs.stroke_width = 2.2;
    c.polyline(ex, exs);
    loco::svg::style pls;
    pls.stroke = "#1f77b4";
    pls.stroke_width = 2;
    pls.dash = "7 4";
    c.polyline(pl, pls);
    for (double t = 0; t <= static_cast<double>(plan.duration) + 1e-9; t += 0.5) {
        const auto s = plan.at(t);
        pose_arrow(s.x, s.y, s.theta, "#1f77b4", tick, 1.2);
    }
    double next = 0;
    for (const auto& f : rec.frames)
        if (f.t + 1e-9 >= next) {
            pose_arrow(d(f.ground.x), d(f.ground.y), d(f.ground.theta), "#d62728", tick * 0.8, 1.0);
            next += 0.5;
        }
    pose_arrow(a.start[0], a.start[1], a.start[2], "#222", 2.2 * tick, 2.5);
    pose_arrow(a.goal[0], a.goal[1], a.goal[2], "#2ca02c", 2.2 * tick, 2.5);
    c.text(a.start[0], a.start[1] - 0.25, "start", 12, "#222", "middle");
    c.text(a.goal[0], a.goal[1] - 0.25, "goal", 12, "#2ca02c", "middle");
    char buf[300];
    std::snprintf(buf, sizeof buf, "loco goal - planned (dashed blue, T = %.2f s, cost %.3f) and executed (red, %.2f s)",
                  static_cast<double>(plan.duration), static_cast<double>(plan.cost), rec.frames.empty() ? 0.0 : rec.frames.back().t);
    c.page_text(10, 18, buf, 13);
    std::snprintf(buf, sizeof buf, "end error %.1f mm, %.2f deg; arrows: heading every 0.5 s; light red: pelvis", 1000 * err_pos,
                  err_heading * 180 / 3.14159265358979);
    c.page_text(10, 34, buf, 12, "#555");
    return c.save(path);
}

template <class Scalar>
int run_goal(const goal_args& a) {
    auto lib_r = loco::load_library<Scalar>(a.library);
    if (!lib_r) {
        std::fprintf(stderr, "loco goal: %s\n", lib_r.err().to_string().c_str());
        return loco_cli::exit_usage;
    }
    const loco::motion_library<Scalar>& lib = lib_r.value();
    loco::control_space_options<Scalar> so;
    for (std::size_t i = 0; i < lib.sample_count(); ++i)
        if (lib.sample(i).backward) so.parametrization = loco::control_parametrization::signed_forward;
    auto space_r = loco::control_space<Scalar>::build(lib, so);
    if (!space_r) {
        std::fprintf(stderr, "loco goal: %s\n", space_r.err().to_string().c_str());
        return loco_cli::exit_usage;
    }
    const loco::control_space<Scalar>& space = space_r.value();
    const bool signed_fwd = space.parametrization() == loco::control_parametrization::signed_forward;

    // Velocity bounds from the hull: (v_f, omega, v_l) -> the space's coordinates, inside = no clamping.
    int hint = -1;
    auto inside = [&](double vf, double om, double vl) {
        const double v0 = signed_fwd ? vf : std::hypot(vf, vl);
        const auto q = space.query({{static_cast<Scalar>(v0), static_cast<Scalar>(om), static_cast<Scalar>(vl)}}, hint);
        if (q.cell >= 0) hint = q.cell;
        if (q.status == loco::locate_status::inside) return true;
        if (q.status != loco::locate_status::clamped) return false;
        // On the hull's boundary up to measurement noise: a measured library's standing and on-the-spot samples are
        // a hair off zero (e.g. v = 2e-7 m/s), which leaves the rest point just outside. 2 mm/s (mrad/s) of clamping
        // is invisible and the follower absorbs it.
        const double d = std::abs(static_cast<double>(q.point[0]) - v0) + std::abs(static_cast<double>(q.point[1]) - om) +
                         std::abs(static_cast<double>(q.point[2]) - vl);
        return d < 2e-3;
    };
    std::array<double, 3> search{{0, 0, 0}};
    for (std::size_t i = 0; i < space.sample_count(); ++i)
        for (std::size_t k = 0; k < 3; ++k) search[k] = std::max(search[k], std::abs(static_cast<double>(space.coordinates(i)[k])));
    lp::hull_bounds_report hb;
    lp::goal_plan_options po;
    po.nodes = a.nodes;
    po.bounds = lp::goal_bounds_from_hull(inside, search, signed_fwd, po.bounds, 0.95, &hb);
    if (!hb.ok) {
        std::fprintf(stderr, "loco goal: %s: %s\n", a.library.c_str(), hb.message);
        return loco_cli::exit_usage;
    }

    // Plan.
    const loco::ground_pose<double> from{a.start[0], a.start[1], a.start[2]}, to{a.goal[0], a.goal[1], a.goal[2]};
    auto plan_r = lp::plan_goal(from, to, po);
    if (!plan_r) {
        std::fprintf(stderr, "loco goal: %s\n", plan_r.err().message.c_str());
        return loco_cli::exit_failure;
    }
    const lp::goal_plan<double>& plan = plan_r.value();

    // Follow: the plan as a reference trajectory plus its exact feed-forward commands, one per frame (velocities at
    // the middle of the frame), through the runtime's path follower.
    const double dt = 1.0 / a.fps;
    lp::trajectory ref;
    std::vector<lp::command> cmds;
    const auto samples = plan.resample(dt);
    for (const auto& s : samples) {
        ref.t.push_back(s.t);
        ref.pose.push_back({s.x, s.y, s.theta});
        const auto m = plan.at(s.t + 0.5 * dt);
        lp::command c;
        c.t = s.t;
        c.v = std::hypot(std::max(m.v_f, 0.0), m.v_l);
        c.omega = m.omega;
        c.v_lateral = m.v_l;
        cmds.push_back(c);
    }
    cmds.back().v = cmds.back().omega = cmds.back().v_lateral = 0;
    loco::controller_options<Scalar> co;
    co.filter.enabled = a.filter;
    const loco::controller<Scalar> ctrl(lib, space, co);
    loco::controller_context<Scalar> ctx;
    if (!ctrl.resize(ctx)) {
        std::fprintf(stderr, "loco goal: cannot size a controller context for %s\n", a.library.c_str());
        return loco_cli::exit_failure;
    }
    ctx.reset({static_cast<Scalar>(a.start[0]), static_cast<Scalar>(a.start[1]), static_cast<Scalar>(a.start[2])});
    loco::motion_recording<Scalar> rec;
    rec.name = "goal";
    rec.frame_time = dt;
    auto input_of = [&](const lp::command& c) {
        const double vf = std::sqrt(std::max(c.v * c.v - c.v_lateral * c.v_lateral, 0.0));
        return std::array<Scalar, 3>{{static_cast<Scalar>(signed_fwd ? vf : c.v), static_cast<Scalar>(c.omega),
                                      static_cast<Scalar>(c.v_lateral)}};
    };
    auto ground = [&]() {
        const auto& g = ctx.ground();
        return loco::ground_pose<double>{static_cast<double>(g.x), static_cast<double>(g.y), static_cast<double>(g.theta)};
    };
    lp::path_follower follower(ref, &cmds);
    double t = 0;
    int clamped_frames = 0;
    double max_clamp = 0;  // largest |applied - filtered| input of a clamped frame (velocity units)
    auto note_clamp = [&]() {
        const auto& r = rec.frames.back().report;
        if (r.status != loco::locate_status::clamped) return;
        ++clamped_frames;
        double d = 0;
        for (std::size_t k = 0; k < 3; ++k) d += std::abs(static_cast<double>(r.applied[k]) - static_cast<double>(r.filtered[k]));
        max_clamp = std::max(max_clamp, d);
    };
    const int max_frames = static_cast<int>(std::ceil((static_cast<double>(plan.duration) * 3 + a.settle_max + 10) * a.fps));
    int frame = 0;
    for (; !follower.finished() && frame < max_frames; ++frame) {
        const lp::command c = follower.command_for(ground(), dt);
        t += dt;
        loco::record_step(ctrl, ctx, static_cast<Scalar>(dt), input_of(c), rec, t);
        note_clamp();
    }
    const double follow_end = t;

    // Final feedback phase: proportional control of the moving frame onto the goal (body-frame errors), with speeds
    // capped to a slow shuffle, until within k_position_settle / k_heading_settle; then stand.
    auto errors = [&](double& ef, double& el, double& eth) {
        const auto g = ground();
        const double ex = a.goal[0] - g.x, ey = a.goal[1] - g.y, c = std::cos(g.theta), s = std::sin(g.theta);
        ef = c * ex + s * ey;
        el = -s * ex + c * ey;
        eth = loco::angle_difference(a.goal[2], g.theta);
    };
    const double k_gain = 1.5;  // 1/s
    const double cap_v = 0.25 * po.bounds.velocity_max[0] + 0.05, cap_l = 0.5 * po.bounds.velocity_max[2];
    const double cap_w = 0.5 * std::min(po.bounds.velocity_max[1], -po.bounds.velocity_min[1]);
    int settle_frames = 0;
    for (; settle_frames < static_cast<int>(a.settle_max * a.fps); ++settle_frames) {
        double ef, el, eth;
        errors(ef, el, eth);
        if (std::hypot(ef, el) < k_position_settle && std::abs(eth) < k_heading_settle) break;
        lp::command c;
        const double vf = std::clamp(k_gain * ef, signed_fwd ? -cap_v : 0.0, cap_v);
        c.v_lateral = std::clamp(k_gain * el, -cap_l, cap_l);
        c.omega = std::clamp(k_gain * eth, -cap_w, cap_w);
        c.v = std::hypot(std::max(vf, 0.0), c.v_lateral);
        t += dt;
        auto in = input_of(c);
        if (signed_fwd) in[0] = static_cast<Scalar>(vf);
        loco::record_step(ctrl, ctx, static_cast<Scalar>(dt), in, rec, t);
        note_clamp();
    }
    // Stand for half a second (the input filter, when on, brings the velocities to rest).
    for (int i = 0; i < static_cast<int>(std::ceil(0.5 * a.fps)); ++i) {
        t += dt;
        loco::record_step(ctrl, ctx, static_cast<Scalar>(dt), std::array<Scalar, 3>{{0, 0, 0}}, rec, t);
    }
    double ef, el, eth;
    errors(ef, el, eth);
    const double err_pos = std::hypot(ef, el), err_heading = std::abs(eth);
    const bool reached = err_pos <= k_position_goal && err_heading <= k_heading_goal;

    // Outputs.
    loco::gltf_options go;  // OUT.glb / OUT.gltf: glTF 2.0 on a floor; anything else: BVH
    go.boxes = loco::gltf_stage<Scalar>({&rec});
    if (auto w = loco::is_gltf_path(a.out) ? loco::write_recording_gltf(a.out, {&rec}, lib, go)
                                           : loco::write_recording_bvh(a.out, rec, lib);
        !w) {
        std::fprintf(stderr, "loco goal: %s\n", w.err().to_string().c_str());
        return loco_cli::exit_failure;
    }
    if (!a.trace.empty())
        if (auto w = loco::write_trace_csv(a.trace, rec); !w) {
            std::fprintf(stderr, "loco goal: %s\n", w.err().to_string().c_str());
            return loco_cli::exit_failure;
        }
    if (!a.svg.empty())
        if (auto w = write_goal_svg(a.svg, plan, rec, a, err_pos, err_heading); !w) {
            std::fprintf(stderr, "loco goal: %s\n", w.err().to_string().c_str());
            return loco_cli::exit_failure;
        }
    loco_cli::json_object j;
    j.add("command", "goal");
    loco_cli::json_object pj;
    pj.add("duration", static_cast<double>(plan.duration))
        .add("cost", static_cast<double>(plan.cost))
        .add("nodes", a.nodes)
        .add("sqp_iterations", plan.report.iterations)
        .add("attempts", plan.attempts)
        .add("constraint_violation", plan.report.constraint_violation)
        .add("stationarity", plan.report.stationarity)
        .add("status", lp::to_string(plan.report.status));
    j.add("plan", pj);
    loco_cli::json_object bj;
    bj.add("v_forward", std::vector<double>{po.bounds.velocity_min[0], po.bounds.velocity_max[0]})
        .add("omega", std::vector<double>{po.bounds.velocity_min[1], po.bounds.velocity_max[1]})
        .add("v_lateral", std::vector<double>{po.bounds.velocity_min[2], po.bounds.velocity_max[2]})
        .add("ellipsoid_radii", std::vector<double>{po.bounds.ellipsoid_radii[0], po.bounds.ellipsoid_radii[1],
                                                    po.bounds.ellipsoid_radii[2]});
    j.add("bounds", bj);
    j.add("frames", static_cast<unsigned long>(rec.frames.size()))
        .add("fps", a.fps)
        .add("follow_time", follow_end)
        .add("settle_time", settle_frames * dt)
        .add("clamped_frames", clamped_frames)
        .add("max_clamp", max_clamp)
        .add("end_position_error", err_pos)
        .add("end_heading_error", err_heading)
        .add("reached", reached)
        .add("bvh", a.out);
    if (!a.trace.empty()) j.add("trace", a.trace);
    if (!a.svg.empty()) j.add("svg", a.svg);
    j.print();
    if (!reached) {
        std::fprintf(stderr,
                     "loco goal: the executed walk ended %.4f m and %.3f deg from the goal (limits %.2f m, %.1f deg)\n",
                     err_pos, err_heading * 180 / 3.14159265358979, k_position_goal, k_heading_goal * 180 / 3.14159265358979);
        return loco_cli::exit_failure;
    }
    return loco_cli::exit_ok;
}

int cmd_goal(int argc, char** argv) {
    const char* name = "goal";
    auto p = loco_cli::parse_args(argc, argv, {"-o", "--out", "--svg", "--trace", "--fps", "--nodes", "--settle"}, {"--filter"});
    if (!p.error.empty()) return loco_cli::usage_error(name, p.error);
    if (p.positional.size() != 7) return loco_cli::usage_error(name, "expected LIB x0 y0 theta0 x1 y1 theta1");
    goal_args a;
    a.library = p.positional[0];
    for (int i = 0; i < 6; ++i) {
        const std::string& s = p.positional[static_cast<std::size_t>(i + 1)];
        char* end = nullptr;
        const double v = std::strtod(s.c_str(), &end);
        if (end == s.c_str() || *end != '\0' || !std::isfinite(v))
            return loco_cli::usage_error(name, "'" + s + "' is not a number (metres, radians)");
        (i < 3 ? a.start[i] : a.goal[i - 3]) = v;
    }
    a.out = p.get("-o", p.get("--out"));
    if (a.out.empty()) return loco_cli::usage_error(name, "missing -o OUT.bvh");
    a.svg = p.get("--svg");
    a.trace = p.get("--trace");
    a.fps = p.get_number("--fps", 60);
    a.nodes = static_cast<int>(p.get_number("--nodes", 60));
    a.settle_max = p.get_number("--settle", 15);
    a.filter = p.has("--filter");
    if (!p.error.empty()) return loco_cli::usage_error(name, p.error);
    if (!(a.fps >= 10 && a.fps <= 1000)) return loco_cli::usage_error(name, "--fps must be in [10, 1000]");
    if (a.nodes < 10 || a.nodes > 400) return loco_cli::usage_error(name, "--nodes must be in [10, 400]");
    if (!(a.settle_max >= 0 && a.settle_max <= 120)) return loco_cli::usage_error(name, "--settle must be in [0, 120] s");
    auto info = loco::peek_library(a.library);
    if (!info) {
        std::fprintf(stderr, "loco goal: %s\n", info.err().to_string().c_str());
        return loco_cli::exit_usage;
    }
    return info->scalar_size == 4 ? run_goal<float>(a) : run_goal<double>(a);
}

}  // namespace

LOCO_CLI_COMMAND("goal", "goal LIB x0 y0 theta0 x1 y1 theta1 -o OUT.bvh|OUT.glb|OUT.gltf [--svg S.svg] [--trace T.csv] [--fps F] [--nodes N] [--filter]",
                 "plan a human-like walk to a goal pose (Mombaur-Truong-Laumond model) and walk it with the controller\n"
                 "Plans from (x0, y0, theta0) to (x1, y1, theta1) (metres, radians, loco's frame: z up, theta counter-\n"
                 "clockwise from +x) with the optimal-control model of Mombaur, Truong and Laumond (2010) inside the\n"
                 "library's velocity hull, then walks it with the reactive controller following the plan, plus a final\n"
                 "feedback phase so that the executed walk ends at the goal (2 cm, 2 deg).\n"
                 "  LIB            motion library file (loco's library format, float or double)\n"
                 "  -o OUT         the animation on the library's skeleton: BVH, or glTF 2.0 by extension (.glb; .gltf + .bin)\n"
                 "  --trace T.csv  per-frame trace, same columns as `loco synth` (t,phase,x,y,theta,v,omega,v_lateral,\n"
                 "                 clamped,v_forward,period,status,cell,sample0,weight0,...)\n"
                 "  --svg S.svg    top view: planned path (dashed blue) and executed path (red), headings every 0.5 s\n"
                 "  --fps F        frame rate of the walk (default 60)\n"
                 "  --nodes N      collocation nodes of the plan (default 60, 10..400)\n"
                 "  --settle S     longest final feedback phase in seconds (default 15)\n"
                 "  --filter       keep the controller's input filter on (default off: the plan is already smooth)\n"
                 "Output: one JSON line {command, plan{duration, cost, nodes, sqp_iterations, attempts, constraint_violation,\n"
                 "stationarity, status}, bounds{v_forward, omega, v_lateral, ellipsoid_radii}, frames, fps, follow_time,\n"
                 "settle_time, clamped_frames, max_clamp (largest |applied - commanded| input of a clamped frame, summed over the\n"
                 "axes), end_position_error (m), end_heading_error (rad), reached, bvh[, trace][, svg]}.\n"
                 "Exit status: 0 reached; 1 planning failed or the walk did not reach the goal (files still written); 2 bad\n"
                 "usage or library file.",
                 cmd_goal);
