// Scenarios: walkers with segment paths, run through the controller with path feedback (planning/path.hpp) and
// recorded (io/recording.hpp). The corridor scenario is the paper's Fig. 12: person A walks along the main
// corridor, side-steps (a diagonal step to the left) to avoid person B, and goes on; B comes straight from the side
// corridor, turns right into the main corridor, stops to let A pass, then continues. Both are synthesised by the
// controller from their commands, not keyframed. By default the paths are first fitted to the library
// (feasible_segments: a library that cannot turn B's 1 m radius at 0.9 m/s walks it slower or wider, one without
// lateral samples detours A's side steps) and the follower keeps its corrections feasible. B's stop is a command of
// 0: on a library with a standing sample (the builder derives one when the clips have none, offline/standing.hpp)
// B comes to rest on both feet; a library without one (built with derive_standing off) cannot stop, and B then
// walks on at the slowest speed the library makes straight ahead while "stopped". wall_clearance() measures a ground
// point against the walls. Offline (allocates).
//
// Geometry (metres, loco world frame): the main corridor runs along +x between the walls y = -1.25 and y = +1.25;
// the side corridor comes from the south (-y) between the walls x = 6 and x = 8 and opens into the main one.
// A starts at (0, -0.5) heading +x; B starts at (7, -7) heading +y.
#ifndef LOCO_PLANNING_SCENARIOS_HPP
#define LOCO_PLANNING_SCENARIOS_HPP

#include <loco/core/result.hpp>
#include <loco/planning/path.hpp>
#include <loco/runtime/controller.hpp>
#include <loco/io/recording.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace loco::planning {

struct scenario_agent {
    std::string name;
    ground_pose<double> start;
    std::vector<segment> segments;
};

struct scenario {
    std::string name;
    std::vector<scenario_agent> agents;
    std::vector<std::array<double, 4>> walls;  // (x0, y0, x1, y1) segments
    std::vector<std::array<double, 4>> floor;  // (x_min, y_min, x_max, y_max): the walkable region is their union
    double duration = 0;                       // s
};

inline scenario corridor_scenario() {
    constexpr double pi = 3.14159265358979323846;
    scenario s;
    s.name = "corridor";
    scenario_agent a;
    a.name = "A";
    a.start = {0.0, -0.5, 0.0};
    a.segments = {segment::straight(4.2, 1.2),        // 3.5 s along the main corridor
                  segment::diagonal(2.0, 0.9, 1.1),   // side-step to the left while walking: v_l ~ 0.45 m/s
                  segment::straight(6.0, 1.2),        // passes B, who waits at (8, -0.6)
                  segment::diagonal(2.0, -0.9, 1.1),  // back to the right-hand lane
                  segment::straight(2.0, 1.2)};
    scenario_agent b;
    b.name = "B";
    b.start = {7.0, -7.0, pi / 2};
    b.segments = {segment::straight(5.4, 1.1),         // up the side corridor
                  segment::arc(1.0, -pi / 2, 0.9),      // right turn into the main corridor (omega < 0)
                  segment::stop(3.0),                   // lets A pass
                  segment::straight(5.0, 1.1)};
    s.agents = {a, b};
    s.walls = {{{-1.0, -1.25, 6.0, -1.25}}, {{8.0, -1.25, 17.0, -1.25}}, {{-1.0, 1.25, 17.0, 1.25}},
               {{6.0, -1.25, 6.0, -8.0}},   {{8.0, -1.25, 8.0, -8.0}}};
    s.floor = {{{-1.0, -1.25, 17.0, 1.25}}, {{6.0, -8.0, 8.0, -1.25}}};
    s.duration = 14.5;
    return s;
}

// Signed clearance of the ground point (x, y): the distance to the nearest wall, positive on the floor, negative
// off it (through a wall). An empty floor counts as everywhere.
inline double wall_clearance(const scenario& sc, double x, double y) noexcept {
    double d = std::numeric_limits<double>::infinity();
    for (const auto& w : sc.walls) {
        const double dx = w[2] - w[0], dy = w[3] - w[1], len2 = dx * dx + dy * dy;
        const double t = len2 > 0 ? std::min(std::max(((x - w[0]) * dx + (y - w[1]) * dy) / len2, 0.0), 1.0) : 0.0;
        d = std::min(d, std::hypot(x - w[0] - t * dx, y - w[1] - t * dy));
    }
    bool inside = sc.floor.empty();
    for (const auto& f : sc.floor) inside = inside || (x >= f[0] && x <= f[2] && y >= f[1] && y <= f[3]);
    return inside ? d : -d;
}

struct scenario_run_options {
    double fps = 60;         // controller steps (and output frames) per second
    double duration = 0;     // s; 0: the scenario's duration
    bool feedback = true;    // path feedback; off: play the open-loop commands
    follower_options follower;
    bool auto_lead = true;   // lead_time = 2 x the controller filter's largest time constant (0 when it is off)
    // Fit the paths to the library (planning/feasibility.hpp): feasible_segments() rewrites each agent's segments
    // (slower or wider turns, detours for lateral moves the library cannot make) and the follower keeps its
    // corrections feasible. Off: the segments as written, the follower unaware of the hull.
    bool feasible = true;
    feasible_path_options feasible_options;
    feasible_path_report* report = nullptr;  // when given, receives each agent's rewrites ("A: segment 2: ...")
};

// Runs every agent of `sc` through `ctrl` (one context each, filter as configured in the controller) and records it.
template <class Scalar, class Skeleton, class FootLock>
result<std::vector<motion_recording<Scalar>>> run_scenario(const controller<Scalar, Skeleton, FootLock>& ctrl, const scenario& sc,
                                                           const scenario_run_options& opt = {}) {
    if (!(opt.fps > 0) || !std::isfinite(opt.fps)) return make_error(error_code::invalid_argument, "fps must be > 0");
    const double duration = opt.duration > 0 ? opt.duration : sc.duration;
    const double dt = 1.0 / opt.fps;
    const auto frames = static_cast<std::size_t>(std::floor(duration * opt.fps + 0.5));
    const bool signed_fw = ctrl.space().parametrization() == control_parametrization::signed_forward;
    std::vector<motion_recording<Scalar>> out;
    const feasibility_table table = opt.feasible ? feasibility_table(ctrl.space()) : feasibility_table();
    for (const auto& ag : sc.agents) {
        feasible_path_report rep;
        const std::vector<segment> segs = opt.feasible ? feasible_segments(ag.segments, table, opt.feasible_options, &rep) : ag.segments;
        if (opt.report)
            for (const auto& line : rep.changes) opt.report->changes.push_back(ag.name + ": " + line);
        auto cmds = segments_to_commands(segs);
        if (!cmds) return make_error(error_code::invalid_argument, "agent " + ag.name + ": " + cmds.err().message);
        const trajectory ref = reference_trajectory(cmds.value(), ag.start, 0.005);
        follower_options fo = opt.follower;
        if (opt.feasible) fo.feasibility = &table;
        if (opt.auto_lead && ctrl.options().filter.enabled) {
            const auto& tcs = ctrl.options().filter.time_constant;
            fo.lead_time = 2.0 * static_cast<double>(std::max(tcs[0], std::max(tcs[1], tcs[2])));
        }
        path_follower follow(ref, &cmds.value(), fo);
        controller_context<Scalar, Skeleton> ctx;
        if (!ctrl.resize(ctx)) return make_error(error_code::mismatch, "the library does not fit the skeleton policy");
        ctx.reset({static_cast<Scalar>(ag.start.x), static_cast<Scalar>(ag.start.y), static_cast<Scalar>(ag.start.theta)});
        motion_recording<Scalar> rec;
        rec.name = ag.name;
        rec.frame_time = dt;
        for (std::size_t f = 0; f < frames; ++f) {
            const ground_pose<double> g{static_cast<double>(ctx.ground().x), static_cast<double>(ctx.ground().y),
                                        static_cast<double>(ctx.ground().theta)};
            const command c = opt.feedback ? follow.command_for(g, dt) : command_at(cmds.value(), static_cast<double>(f) * dt);
            const double first = signed_fw ? forward_speed(c) : c.v;
            record_step(ctrl, ctx, static_cast<Scalar>(dt),
                        {{static_cast<Scalar>(first), static_cast<Scalar>(c.omega), static_cast<Scalar>(c.v_lateral)}}, rec,
                        static_cast<double>(f + 1) * dt);
        }
        out.push_back(std::move(rec));
    }
    return out;
}

}  // namespace loco::planning

#endif
