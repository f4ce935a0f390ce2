// Predefined paths -> velocity commands. Two ways to describe where a walker goes:
//   - a list of segments (walk straight, arc of radius r left/right, turn on the spot, side step or diagonal step
//     holding the heading, stop/wait), each with its speeds; segments_to_commands() turns them into a piecewise
//     constant command schedule (t, v, omega, v_lateral) and reference_trajectory() integrates eq. (2) along it;
//   - a time-parametrised trajectory (x, y, theta)(t) (samples, linearly interpolated); trajectory_command() gives
//     the command at t through the inverse of eq. (2): v_f = x' cos(theta) + y' sin(theta),
//     v_l = -x' sin(theta) + y' cos(theta), omega = theta'.
// path_follower adds feedback: it compares the walker's ground pose with the reference and corrects the command, and
// slows the reference clock when the walker lags (e.g. when the control-space hull clamps its input), so the walker
// stays on the path instead of drifting off it. Commands use the speed parametrization: v = |(v_f, v_l)| >= 0, so
// v_f = sqrt(v^2 - v_l^2) >= 0 (backward commands are clamped to v_f = 0).
// feasible_segments() fits a segment list to what a library can make (planning/feasibility.hpp): slower or wider
// turns, turn-walk-turn detours for lateral moves; with follower_options::feasibility the follower keeps its own
// corrections feasible too.
// Building a path is offline (vectors); path_follower::command_for() is noexcept and allocation-free.
#ifndef LOCO_PLANNING_PATH_HPP
#define LOCO_PLANNING_PATH_HPP

#include <loco/core/angle.hpp>
#include <loco/core/result.hpp>
#include <loco/core/scalar_traits.hpp>
#include <loco/planning/feasibility.hpp>
#include <loco/runtime/root_motion.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace loco::planning {

enum class segment_kind : std::uint8_t {
    straight,  // `distance` m forward at `speed` m/s
    arc,       // `angle` rad along a circle of `radius` m at `speed` m/s; angle > 0 turns left, < 0 right
    turn,      // turn on the spot by `angle` rad at `angular_speed` rad/s (> 0 left)
    side_step, // `distance` m sideways holding the heading at `speed` m/s; distance > 0 = to the left
    diagonal,  // `distance` m forward and `lateral` m sideways (left > 0) holding the heading, total speed `speed`
    stop,      // stand still for `duration` s
};

struct segment {
    segment_kind kind = segment_kind::straight;
    double distance = 0;       // m (straight, side_step, diagonal forward part)
    double lateral = 0;        // m (diagonal)
    double radius = 1;         // m (arc)
    double angle = 0;          // rad (arc, turn)
    double speed = 1;          // m/s (straight, arc, side_step, diagonal)
    double angular_speed = 1;  // rad/s (turn)
    double duration = 0;       // s (stop)
    // m/s (arc): lateral speed held along the arc (> 0 left); `speed` stays the path speed |(v_f, v_l)|, so the
    // ground point still follows the circle while the body is turned by asin(v_lateral / speed) off its tangent.
    double v_lateral = 0;

    static segment straight(double distance, double speed) { segment s; s.kind = segment_kind::straight; s.distance = distance; s.speed = speed; return s; }
    static segment arc(double radius, double angle, double speed) { segment s; s.kind = segment_kind::arc; s.radius = radius; s.angle = angle; s.speed = speed; return s; }
    static segment turn(double angle, double angular_speed) { segment s; s.kind = segment_kind::turn; s.angle = angle; s.angular_speed = angular_speed; return s; }
    static segment side_step(double distance, double speed) { segment s; s.kind = segment_kind::side_step; s.distance = distance; s.speed = speed; return s; }
    static segment diagonal(double forward, double lateral, double speed) { segment s; s.kind = segment_kind::diagonal; s.distance = forward; s.lateral = lateral; s.speed = speed; return s; }
    static segment stop(double duration) { segment s; s.kind = segment_kind::stop; s.duration = duration; return s; }
};

// From time t on (until the next command), walk with (v, omega, v_lateral) (speed parametrization, v >= 0).
struct command {
    double t = 0;
    double v = 0;
    double omega = 0;
    double v_lateral = 0;
};

// Commands of a segment list, one per segment (plus a final stop at the end time). Errors name the segment.
inline result<std::vector<command>> segments_to_commands(const std::vector<segment>& segs, double t0 = 0) {
    std::vector<command> out;
    double t = t0;
    for (std::size_t i = 0; i < segs.size(); ++i) {
        const segment& s = segs[i];
        const std::string who = "segment " + std::to_string(i + 1) + ": ";
        command c;
        c.t = t;
        double dur = 0;
        auto positive = [](double x) { return std::isfinite(x) && x > 0; };
        switch (s.kind) {
            case segment_kind::straight:
                if (!positive(s.speed) || !(s.distance >= 0)) return make_error(error_code::invalid_argument, who + "straight needs speed > 0 and distance >= 0");
                c.v = s.speed;
                dur = s.distance / s.speed;
                break;
            case segment_kind::arc:
                if (!positive(s.speed) || !positive(s.radius) || !std::isfinite(s.angle)) return make_error(error_code::invalid_argument, who + "arc needs speed > 0, radius > 0, finite angle");
                if (!(std::abs(s.v_lateral) < s.speed)) return make_error(error_code::invalid_argument, who + "arc needs |v_lateral| < speed");
                c.v = s.speed;
                c.v_lateral = s.v_lateral;
                c.omega = (s.angle >= 0 ? 1 : -1) * s.speed / s.radius;
                dur = std::abs(s.angle) * s.radius / s.speed;
                break;
            case segment_kind::turn:
                if (!positive(s.angular_speed) || !std::isfinite(s.angle)) return make_error(error_code::invalid_argument, who + "turn needs angular_speed > 0");
                c.omega = (s.angle >= 0 ? 1 : -1) * s.angular_speed;
                dur = std::abs(s.angle) / s.angular_speed;
                break;
            case segment_kind::side_step:
                if (!positive(s.speed) || !std::isfinite(s.distance)) return make_error(error_code::invalid_argument, who + "side_step needs speed > 0");
                c.v = s.speed;
                c.v_lateral = (s.distance >= 0 ? 1 : -1) * s.speed;
                dur = std::abs(s.distance) / s.speed;
                break;
            case segment_kind::diagonal: {
                const double len = std::hypot(s.distance, s.lateral);
                if (!positive(s.speed) || !(s.distance >= 0) || !std::isfinite(s.lateral)) return make_error(error_code::invalid_argument, who + "diagonal needs speed > 0 and forward distance >= 0");
                c.v = s.speed;
                dur = len / s.speed;
                c.v_lateral = len > 0 ? s.speed * s.lateral / len : 0;
                break;
            }
            case segment_kind::stop:
                if (!(s.duration >= 0) || !std::isfinite(s.duration)) return make_error(error_code::invalid_argument, who + "stop needs duration >= 0");
                dur = s.duration;
                break;
        }
        out.push_back(c);
        t += dur;
    }
    command end;
    end.t = t;
    out.push_back(end);
    return out;
}

struct feasible_path_options {
    // Fraction of each turn / lateral bound kept free for the follower's feedback corrections.
    double margin = 0.15;
    // Slower arcs and detours walk at this fraction of the segment's speed or more.
    double min_speed_fraction = 0.3;
    // A widened arc may be walked up to this factor faster than written, when the library turns tighter there.
    double max_turn_speed_factor = 1.25;
};

// What feasible_segments() changed, one line per rewritten segment (for reports).
struct feasible_path_report {
    std::vector<std::string> changes;
};

namespace detail {

// Turn-walk-turn detour for a move of `forward` m and `lateral` m (heading kept at the end): an arc of radius r by
// alpha, a straight of length L at heading alpha, an arc back by -alpha. forward = 2 r sin(alpha) + L cos(alpha),
// lateral = 2 r (1 - cos(alpha)) + L sin(alpha), solved for alpha in (0, pi/2) and L >= 0 (bisection: the lateral
// reached grows with alpha while L stays >= 0). Returns false when the radius is too large for the move.
inline bool detour_geometry(double forward, double lateral, double r, double& alpha, double& straight) {
    const double l = std::abs(lateral);
    if (!(forward > 0) || !(l > 0) || !(r > 0)) return false;
    const double top = 2 * r >= forward ? std::asin(forward / (2 * r)) : 1.5;  // L >= 0 up to here (and alpha < pi/2)
    auto reach = [&](double a) { return 2 * r * (1 - std::cos(a)) + (forward - 2 * r * std::sin(a)) * std::tan(a); };
    if (reach(top) < l) return false;
    double lo = 0, hi = top;
    for (int it = 0; it < 60; ++it) {
        const double m = 0.5 * (lo + hi);
        (reach(m) < l ? lo : hi) = m;
    }
    alpha = 0.5 * (lo + hi);
    straight = std::max((forward - 2 * r * std::sin(alpha)) / std::cos(alpha), 0.0);
    return true;
}

}  // namespace detail

// Rewrites a segment list into one the library can make (offline):
//   - an arc whose turn rate speed / radius is outside the library's turn interval at that speed (less `margin`) is
//     walked slower, at the largest speed where it is feasible (same geometry), down to min_speed_fraction of its
//     speed; below that it is widened to the tightest radius the library makes (max_curvature, at no less than
//     min_speed_fraction of its speed), keeping the corner
//     where its entry and exit lines cross (the straights before and after it are shortened accordingly);
//   - a side or diagonal step whose lateral speed the library cannot make holding the heading becomes a detour
//     (turn, walk, turn: arc, straight, arc back to the heading) ending at the same place; its speed is the largest
//     <= the step's speed at which the detour's turns are feasible, its radius that speed over the turn bound.
// Other segments, and feasible ones, are kept. Segments that cannot be made feasible are kept and reported.
inline std::vector<segment> feasible_segments(const std::vector<segment>& segs, const feasibility_table& table,
                                              const feasible_path_options& o = {}, feasible_path_report* report = nullptr) {
    std::vector<segment> out;
    auto note = [&](std::size_t i, const std::string& what) {
        if (report) report->changes.push_back("segment " + std::to_string(i + 1) + ": " + what);
    };
    double shorten_next = 0;  // m taken off the next straight by a widened arc
    for (std::size_t i = 0; i < segs.size(); ++i) {
        const segment& s = segs[i];
        if (s.kind == segment_kind::arc && s.radius > 0 && s.speed > 0) {
            const double sg = s.angle >= 0 ? 1.0 : -1.0;
            // In the speed parametrization a turn may carry a lateral speed (turn_any); first without one.
            const bool crab = !table.signed_forward();
            double v = table.speed_for_curvature(sg / s.radius, s.speed, o.margin);
            bool with_lateral = false;
            if (v < s.speed && crab) {
                const double v2 = table.speed_for_curvature(sg / s.radius, s.speed, o.margin, true);
                if (v2 > v) {
                    v = v2;
                    with_lateral = true;
                }
            }
            // The lateral speed that goes with the turn: the middle of the slice's cut at that turn rate.
            auto crab_lateral = [&](double speed, double omega) {
                const interval li = table.lateral_for_turn(speed, omega);
                return li.empty() || li.contains(0.0) ? 0.0 : std::max(std::min(0.5 * (li.lo + li.hi), 0.9 * speed), -0.9 * speed);
            };
            if (v >= s.speed) {
                segment t = s;
                if (with_lateral) t.v_lateral = crab_lateral(s.speed, sg * s.speed / s.radius);
                out.push_back(t);
                if (with_lateral) note(i, "arc turned with a lateral speed of " + std::to_string(t.v_lateral) + " m/s");
            } else if (v >= o.min_speed_fraction * s.speed) {
                segment t = s;
                t.speed = v;
                if (with_lateral) t.v_lateral = crab_lateral(v, sg * v / s.radius);
                out.push_back(t);
                note(i, "arc slowed from " + std::to_string(s.speed) + " to " + std::to_string(v) + " m/s" +
                            (with_lateral ? ", lateral speed " + std::to_string(t.v_lateral) + " m/s" : std::string()));
            } else {
                // Wider: the tightest curvature the library makes, keeping the corner (the crossing of the arc's
                // entry and exit tangents): the arc starts d = (R - r) tan(|angle| / 2) earlier on the straight
                // before it and ends d further on, so the next straight (after any stops) is d shorter.
                const double floor_speed = std::min(o.min_speed_fraction * s.speed, table.speed_range().hi);
                auto cap = table.max_curvature(sg > 0 ? 1 : -1, o.max_turn_speed_factor * s.speed, o.margin, false, floor_speed);
                bool wide_lateral = false;
                if (crab) {
                    const auto cap2 = table.max_curvature(sg > 0 ? 1 : -1, o.max_turn_speed_factor * s.speed, o.margin, true, floor_speed);
                    if (cap2.first > cap.first) {
                        cap = cap2;
                        wide_lateral = true;
                    }
                }
                const double half = std::tan(0.5 * std::min(std::abs(s.angle), 3.0));
                double prev = (!out.empty() && out.back().kind == segment_kind::straight) ? out.back().distance : 0.0;
                double next = 0;
                for (std::size_t j = i + 1; j < segs.size(); ++j) {
                    if (segs[j].kind == segment_kind::stop) continue;
                    if (segs[j].kind == segment_kind::straight) next = segs[j].distance;
                    break;
                }
                if (!(cap.first > 0) || !(half > 0) || !(std::min(prev, next) > 0)) {
                    out.push_back(s);
                    note(i, "arc infeasible at every speed and cannot be widened; kept");
                    continue;
                }
                double r = 1.0 / cap.first;
                const double d_max = std::min(prev, next);
                if ((r - s.radius) * half > d_max) r = s.radius + d_max / half;
                const double d = (r - s.radius) * half;
                out.back().distance -= d;
                shorten_next += d;
                segment t = s;
                t.radius = r;
                t.speed = cap.second;
                if (wide_lateral) t.v_lateral = crab_lateral(t.speed, sg * t.speed / r);
                out.push_back(t);
                note(i, "arc widened from radius " + std::to_string(s.radius) + " to " + std::to_string(r) + " m at " +
                            std::to_string(cap.second) + " m/s (corner kept)" +
                            (wide_lateral ? ", lateral speed " + std::to_string(t.v_lateral) + " m/s" : std::string()));
            }
            continue;
        }
        if (s.kind == segment_kind::straight && shorten_next > 0) {
            segment t = s;
            t.distance = std::max(t.distance - shorten_next, 0.0);
            shorten_next = 0;
            out.push_back(t);
            continue;
        }
        const bool lateral_move = (s.kind == segment_kind::side_step || s.kind == segment_kind::diagonal) && s.speed > 0;
        if (!lateral_move) {
            out.push_back(s);
            continue;
        }
        const double fwd = s.kind == segment_kind::side_step ? 0.0 : s.distance;
        const double lat = s.kind == segment_kind::side_step ? s.distance : s.lateral;
        const double len = std::hypot(fwd, lat);
        const double vl = len > 0 ? s.speed * lat / len : 0.0;
        const interval li = table.lateral(table.axis_speed(std::sqrt(std::max(s.speed * s.speed - vl * vl, 0.0)), vl));
        if (li.shrunk(o.margin).contains(vl)) {
            out.push_back(s);
            continue;
        }
        // Detour: the fastest speed (down to min_speed_fraction of the step's) whose turn radius fits the move, the
        // move lengthened, when it must be, by up to the whole of the straight after it (its forward distance then
        // comes off that straight).
        const double spare = (i + 1 < segs.size() && segs[i + 1].kind == segment_kind::straight) ? segs[i + 1].distance : 0.0;
        bool done = false;
        for (double extra = 0; extra <= spare + 1e-9 && !done; extra += std::max(0.25, 1e-3 * spare)) {
            for (double f = 1.0; f >= o.min_speed_fraction - 1e-9 && !done; f -= 0.05) {
                const double v = f * s.speed;
                const interval w = table.turn(v);
                if (w.empty()) continue;
                const double bound = lat > 0 ? w.shrunk(o.margin).hi : -w.shrunk(o.margin).lo;
                if (!(bound > 1e-6)) continue;
                const double r = v / bound;
                double alpha = 0, straight = 0;
                if (!detail::detour_geometry(fwd + extra, lat, r, alpha, straight)) continue;
                const double sg = lat > 0 ? 1.0 : -1.0;
                out.push_back(segment::arc(r, sg * alpha, v));
                if (straight > 1e-6) out.push_back(segment::straight(straight, v));
                out.push_back(segment::arc(r, -sg * alpha, v));
                if (extra > 0) {
                    segment nx = segs[i + 1];
                    nx.distance = std::max(nx.distance - extra, 0.0);
                    out.push_back(nx);
                    ++i;  // the next straight is consumed here
                }
                note(i - (extra > 0 ? 1 : 0), "lateral move -> detour: arcs of radius " + std::to_string(r) + " m by " +
                                                  std::to_string(alpha) + " rad around a straight of " +
                                                  std::to_string(straight) + " m at " + std::to_string(v) + " m/s, " +
                                                  std::to_string(extra) + " m taken from the next straight");
                done = true;
            }
        }
        if (!done) {
            out.push_back(s);
            note(i, "lateral move infeasible and no detour fits; kept");
        }
    }
    return out;
}

// Command in force at time t (the last one with c.t <= t; the first before it).
inline command command_at(const std::vector<command>& cmds, double t) noexcept {
    if (cmds.empty()) return {};
    std::size_t lo = 0, hi = cmds.size();
    while (hi - lo > 1) {
        const std::size_t mid = (lo + hi) / 2;
        if (cmds[mid].t <= t) lo = mid;
        else hi = mid;
    }
    return cmds[lo];
}

// Forward speed of a (v, v_lateral) command: sqrt(max(v^2 - v_l^2, 0)).
inline double forward_speed(const command& c) noexcept {
    const double d = c.v * c.v - c.v_lateral * c.v_lateral;
    return d > 0 ? std::sqrt(d) : 0.0;
}

// A sampled time-parametrised trajectory (x, y, theta)(t), t strictly increasing; theta unwrapped.
struct trajectory {
    std::vector<double> t;
    std::vector<ground_pose<double>> pose;

    bool empty() const noexcept { return t.empty(); }
    double end_time() const noexcept { return t.empty() ? 0 : t.back(); }

    // Pose at time t (linear interpolation; clamped to the ends). noexcept, no allocation.
    ground_pose<double> at(double time) const noexcept {
        if (t.empty()) return {};
        if (time <= t.front()) return pose.front();
        if (time >= t.back()) return pose.back();
        const std::size_t i = static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), time) - t.begin()) - 1;
        const double a = (time - t[i]) / (t[i + 1] - t[i]);
        ground_pose<double> p;
        p.x = pose[i].x + a * (pose[i + 1].x - pose[i].x);
        p.y = pose[i].y + a * (pose[i + 1].y - pose[i].y);
        p.theta = pose[i].theta + a * (pose[i + 1].theta - pose[i].theta);
        return p;
    }
};

// Integrates eq. (2) along a command schedule from `start`, sampled every dt (exact arcs per sample).
inline trajectory reference_trajectory(const std::vector<command>& cmds, const ground_pose<double>& start, double dt = 0.01) {
    trajectory tr;
    if (cmds.empty() || !(dt > 0)) return tr;
    ground_pose<double> p = start;
    double theta_unwrapped = start.theta;
    double t = cmds.front().t;
    const double t_end = cmds.back().t;
    tr.t.push_back(t);
    tr.pose.push_back(p);
    while (t < t_end - 1e-12) {
        const command c = command_at(cmds, t + 1e-12);
        // Do not step across a command change.
        double next = t_end;
        for (const auto& k : cmds)
            if (k.t > t + 1e-12) { next = k.t; break; }
        const double h = std::min(dt, next - t);
        p = integrate_ground(p, forward_speed(c), c.omega, c.v_lateral, h);
        theta_unwrapped += c.omega * h;
        t += h;
        tr.t.push_back(t);
        ground_pose<double> q = p;
        q.theta = theta_unwrapped;
        tr.pose.push_back(q);
    }
    return tr;
}

// Inverse of eq. (2) by central differences of the trajectory at t (step h): the command that follows it.
inline command trajectory_command(const trajectory& tr, double t, double h = 1e-3) noexcept {
    command c;
    c.t = t;
    if (tr.t.size() < 2) return c;
    const ground_pose<double> a = tr.at(t - h), b = tr.at(t + h), m = tr.at(t);
    const double span_t = std::min(t + h, tr.end_time()) - std::max(t - h, tr.t.front());
    if (!(span_t > 0)) return c;
    const double xd = (b.x - a.x) / span_t, yd = (b.y - a.y) / span_t;
    c.omega = (b.theta - a.theta) / span_t;
    const double vf = xd * std::cos(m.theta) + yd * std::sin(m.theta);
    c.v_lateral = -xd * std::sin(m.theta) + yd * std::cos(m.theta);
    c.v = std::hypot(std::max(vf, 0.0), c.v_lateral);
    return c;
}

struct follower_options {
    double k_position = 1.5;  // 1/s: forward and lateral position error -> speed correction
    double k_heading = 2.0;   // 1/s: heading error -> angular velocity correction
    double max_correction_speed = 0.4;   // m/s, per axis
    double max_correction_omega = 0.6;   // rad/s
    double lag_slowdown = 0.5;  // m: reference clock slows linearly to 0 as the along-path lag reaches this
    double stand_position_band = 0.25;  // m: while the reference stands, smaller position errors are not corrected
    double stand_heading_band = 0.15;   // rad: same for the heading
    // s: the feed-forward command is taken this far ahead of the reference clock, to compensate the lag of the
    // controller's input filter (a critically damped filter delays a ramp by 2 time constants). 0: no lead.
    double lead_time = 0;
    // What the library can make (must outlive the follower), or null. With it, the lateral correction is kept inside
    // the library's lateral interval (less `feasibility_margin`) and the rest of it turns the walker towards the path
    // instead (k_lateral_heading rad/s per m/s of lateral speed it cannot make: a nonholonomic walker reaches a lateral
    // offset by heading towards it); and a turn rate beyond the turn interval at the commanded speed slows the walker
    // to the speed at which the same curvature is feasible (or, when there is none, speeds it up to the slowest
    // speed at which the turn rate is).
    const feasibility_table* feasibility = nullptr;
    double feasibility_margin = 0.1;
    // A turn rate the library makes only faster may speed the walker up to this factor.
    double max_speed_up = 1.5;
    // m/s: a library whose slowest sample is slower than this stands (a 0 command is clamped onto that sample).
    double standing_speed = 0.1;
    double k_lateral_heading = 1.5;
};

// Tracks a reference trajectory with feedback. The reference clock tau runs with time but slows when the walker lags
// behind (a clamped input cannot keep up): the reference waits rather than running away.
class path_follower {
public:
    // `ref` (and `commands` when given) must outlive the follower. With the command schedule the feed-forward
    // command is exact (command_at); without it, it comes from the trajectory by the inverse of eq. (2).
    path_follower(const trajectory& ref, const std::vector<command>* commands = nullptr, const follower_options& o = {}) noexcept
        : m_ref(&ref), m_commands(commands), m_options(o), m_tau(ref.t.empty() ? 0.0 : ref.t.front()) {}

    double reference_time() const noexcept { return m_tau; }
    bool finished() const noexcept { return m_tau >= m_ref->end_time(); }

    // The command for the next step of dt seconds given the walker's current ground pose.
    command command_for(const ground_pose<double>& walker, double dt) noexcept {
        const ground_pose<double> r = m_ref->at(m_tau);
        command c;  // at the end of the reference: stand
        {
            const double tc = std::min(m_tau + m_options.lead_time, m_ref->end_time());
            if (tc < m_ref->end_time())
                c = m_commands && !m_commands->empty() ? command_at(*m_commands, tc) : trajectory_command(*m_ref, tc);
        }
        // Error in the walker's frame.
        const double ex = r.x - walker.x, ey = r.y - walker.y;
        const double cs = std::cos(walker.theta), sn = std::sin(walker.theta);
        const double e_f = cs * ex + sn * ey, e_l = -sn * ex + cs * ey;
        const double e_th = angle_difference(r.theta, walker.theta);
        auto clampd = [](double x, double m) { return x > m ? m : (x < -m ? -m : x); };
        double vf = std::max(std::sqrt(std::max(c.v * c.v - c.v_lateral * c.v_lateral, 0.0)) +
                                 clampd(m_options.k_position * e_f, m_options.max_correction_speed), 0.0);
        double vl = c.v_lateral + clampd(m_options.k_position * e_l, m_options.max_correction_speed);
        const bool moving = c.v > 1e-6 || std::abs(c.omega) > 1e-6;
        const double omega_ff = c.omega;
        const double e_l_path = -std::sin(r.theta) * ex + std::cos(r.theta) * ey;  // across the path (reference frame)
        // (`moving` looks ahead by lead_time: the walker starts braking before the reference stops.)
        // Standing: a dead band, so that a stop is a stop (no creeping or fidgeting for small errors).
        // (Being ahead of a standing reference is accepted: the speed parametrization cannot step back.)
        if (!moving && e_f < m_options.stand_position_band && std::abs(e_l) < m_options.stand_position_band) vf = vl = 0;
        if (moving || std::abs(e_th) >= m_options.stand_heading_band)
            c.omega += clampd(m_options.k_heading * e_th, m_options.max_correction_omega);
        if (m_options.feasibility && moving) {
            const feasibility_table& T = *m_options.feasibility;
            const interval li = T.lateral(T.axis_speed(vf, vl));
            // Never narrower than the feed-forward lateral speed (a planned turn may carry one).
            const double ff = c.v_lateral;
            const interval lk = li.shrunk(m_options.feasibility_margin);
            const double lo = std::min(lk.empty() ? 0.0 : lk.lo, ff);
            const double hi = std::max(lk.empty() ? 0.0 : lk.hi, ff);
            const double vl_ok = std::min(std::max(vl, lo), hi);
            // The part of the lateral correction the library cannot make turns the walker towards the path. The
            // offset is measured across the path (the reference's frame): measured across the walker, a walker
            // ahead of the reference and turned off it would see its along-path lead as a lateral offset.
            const double asked = vl - ff;
            const double unmade = std::abs(asked) > 1e-9 ? std::min(std::abs(vl - vl_ok) / std::abs(asked), 1.0) : 0.0;
            c.omega += clampd(m_options.k_lateral_heading * unmade * clampd(m_options.k_position * e_l_path, m_options.max_correction_speed),
                              m_options.max_correction_omega);
            vl = vl_ok;
            const double s = T.axis_speed(vf, vl);
            const interval w = T.signed_forward() || std::abs(vl) < 1e-9 ? T.turn(s) : T.turn_any(s);
            if (s > 1e-6 && !w.empty() && !w.shrunk(m_options.feasibility_margin).contains(c.omega)) {
                const double slow = T.speed_for_curvature(c.omega / s, s, m_options.feasibility_margin,
                                                          !T.signed_forward() && std::abs(vl) >= 1e-9);
                if (slow > 0 && slow < s) {
                    const double k = slow / s;
                    vf *= k;
                    vl *= k;
                    c.omega *= k;
                } else {
                    // Not at any slower speed (some libraries turn one way only when walking fast enough): the
                    // slowest faster speed, up to max_speed_up times this one, at which the turn rate is feasible.
                    for (std::size_t k = 0; k < T.size(); ++k) {
                        const double sk = T.speed_at(k);
                        if (sk <= s || sk > m_options.max_speed_up * s) continue;
                        const interval wk = T.signed_forward() || std::abs(vl) < 1e-9 ? T.turn(sk) : T.turn_any(sk);
                        if (wk.shrunk(m_options.feasibility_margin).contains(c.omega)) {
                            vf *= sk / s;
                            vl *= sk / s;
                            break;
                        }
                    }
                }
            }
        }
        if (m_options.feasibility) {
            // Slower than a library without a standing sample walks (a stop, or a crawl): the hull would clamp the
            // command to its nearest point, which may turn either way. Walk instead at the slowest speed at which
            // the turn rate asked for (else a straight walk) is feasible. Walking on, the walker is steered back to
            // the path's line (heading and cross-path offset, the lateral speed being left out).
            const feasibility_table& T = *m_options.feasibility;
            if (T.size() > 0 && T.speed_range().lo > m_options.standing_speed && T.axis_speed(vf, vl) < T.speed_range().lo) {
                const double steer = omega_ff + clampd(m_options.k_heading * e_th, m_options.max_correction_omega) +
                                     clampd(m_options.k_lateral_heading * clampd(m_options.k_position * e_l_path, m_options.max_correction_speed),
                                            m_options.max_correction_omega);
                double found = -1;
                for (const double want : {steer, 0.0}) {
                    for (std::size_t k = 0; k < T.size() && found < 0; ++k) {
                        const interval w = T.turn(T.speed_at(k));
                        if (w.shrunk(m_options.feasibility_margin).contains(want)) found = T.speed_at(k);
                    }
                    if (found >= 0) {
                        c.omega = want;
                        break;
                    }
                }
                if (found >= 0) {
                    vf = found;
                    vl = 0;
                }
            }
        }
        c.v_lateral = vl;
        c.v = std::hypot(vf, vl);
        // Reference clock: slow down when the reference is ahead along the path by more than a little.
        const double lag = std::max(e_f, 0.0);
        const double rate = m_options.lag_slowdown > 0 ? std::max(0.0, 1.0 - lag / m_options.lag_slowdown) : 1.0;
        m_tau = std::min(m_tau + dt * (moving ? std::max(rate, 0.1) : 1.0), m_ref->end_time());
        return c;
    }

private:
    const trajectory* m_ref;
    const std::vector<command>* m_commands;
    follower_options m_options;
    double m_tau = 0;
};

// Parses a path file: one segment per line, '#' starts a comment, blank lines ignored. Angles in radians, or in
// degrees with a 'd' suffix (90d). Lines:
//   straight DISTANCE SPEED        arc RADIUS ANGLE SPEED (ANGLE > 0 left)     turn ANGLE ANGULAR_SPEED
//   side DISTANCE SPEED (> 0 left) diagonal FORWARD LATERAL SPEED            stop DURATION
// Errors name the line and column.
inline result<std::vector<segment>> parse_path(const std::string& text, const std::string& file = {}) {
    std::vector<segment> out;
    std::size_t pos = 0;
    int line_no = 0;
    while (pos <= text.size()) {
        std::size_t eol = text.find('\n', pos);
        if (eol == std::string::npos) eol = text.size();
        std::string line = text.substr(pos, eol - pos);
        pos = eol + 1;
        ++line_no;
        if (const auto h = line.find('#'); h != std::string::npos) line.resize(h);
        std::vector<std::pair<std::string, int>> words;
        for (std::size_t i = 0; i < line.size();) {
            while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
            const std::size_t b = i;
            while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
            if (i > b) words.push_back({line.substr(b, i - b), static_cast<int>(b) + 1});
        }
        if (words.empty()) {
            if (eol == text.size()) break;
            continue;
        }
        auto err = [&](const std::string& m, int col) { return make_error(error_code::parse_error, m, file, line_no, col); };
        std::vector<double> v;
        for (std::size_t k = 1; k < words.size(); ++k) {
            std::string w = words[k].first;
            bool deg = false;
            if (!w.empty() && (w.back() == 'd' || w.back() == 'D')) {
                deg = true;
                w.pop_back();
            }
            char* end = nullptr;
            const double x = std::strtod(w.c_str(), &end);
            if (w.empty() || end != w.c_str() + w.size() || !std::isfinite(x))
                return err("'" + words[k].first + "' is not a number", words[k].second);
            v.push_back(deg ? x * 3.14159265358979323846 / 180.0 : x);
        }
        const std::string& kw = words[0].first;
        auto need = [&](std::size_t n) { return v.size() == n; };
        segment s;
        if (kw == "straight" && need(2)) s = segment::straight(v[0], v[1]);
        else if (kw == "arc" && need(3)) s = segment::arc(v[0], v[1], v[2]);
        else if (kw == "turn" && need(2)) s = segment::turn(v[0], v[1]);
        else if (kw == "side" && need(2)) s = segment::side_step(v[0], v[1]);
        else if (kw == "diagonal" && need(3)) s = segment::diagonal(v[0], v[1], v[2]);
        else if (kw == "stop" && need(1)) s = segment::stop(v[0]);
        else
            return err("expected 'straight D SPEED', 'arc R ANGLE SPEED', 'turn ANGLE RATE', 'side D SPEED', "
                       "'diagonal F L SPEED' or 'stop S', got '" + line + "'", words[0].second);
        out.push_back(s);
        if (eol == text.size()) break;
    }
    if (out.empty()) return make_error(error_code::parse_error, "path has no segment", file);
    if (auto c = segments_to_commands(out); !c) return make_error(error_code::invalid_argument, c.err().message, file);
    return out;
}

}  // namespace loco::planning

#endif
