// `loco synth`, `loco follow`, `loco demo`, `loco bench-step`: the reactive controller driven from the command line.
#include "cli.hpp"

#include <loco/io/gltf.hpp>
#include <loco/io/gltf_viewer.hpp>
#include <loco/io/library_io.hpp>
#include <loco/io/motion_output.hpp>
#include <loco/planning/path.hpp>
#include <loco/planning/scenarios.hpp>
#include <loco/runtime/control_space.hpp>
#include <loco/runtime/controller.hpp>
#include <loco/runtime/foot_lock.hpp>
#include <loco/runtime/crowd.hpp>
#include <loco/io/recording.hpp>

#include "builtin_library.hpp"
#include "../../examples/crowd/frame_pool.hpp"  // bench-step --threads: the crowd example's std::thread pool

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <utility>
#include <vector>

namespace {

namespace lp = loco::planning;

template <class To, class From>
loco::motion_library<To> convert_library(const loco::motion_library<From>& lib) {
    if constexpr (std::is_same<To, From>::value) {
        return lib;
    } else {
        const auto& d = lib.data();
        loco::motion_library_data<To> o;
        o.skeleton = d.skeleton;
        o.root_position_dofs = d.root_position_dofs;
        o.root_rotation_dofs = d.root_rotation_dofs;
        o.root_rotation_order = d.root_rotation_order;
        o.root_joint = d.root_joint;
        o.carrier_dofs = d.carrier_dofs;
        for (From x : d.carrier_values) o.carrier_values.push_back(static_cast<To>(x));
        for (std::size_t k = 0; k < 4; ++k) o.carrier_rotation[k] = static_cast<To>(d.carrier_rotation[k]);
        for (std::size_t k = 0; k < 3; ++k) o.carrier_position[k] = static_cast<To>(d.carrier_position[k]);
        for (std::size_t k = 0; k < 4; ++k) {
            o.file_to_world[k] = static_cast<To>(d.file_to_world[k]);
            o.base_rotation[k] = static_cast<To>(d.base_rotation[k]);
        }
        o.channels = d.channels;
        o.harmonics = d.harmonics;
        for (const auto& s : d.samples) {
            loco::sample_info<To> t;
            t.name = s.name;
            t.v = static_cast<To>(s.v);
            t.omega = static_cast<To>(s.omega);
            t.v_lateral = static_cast<To>(s.v_lateral);
            t.v_forward = static_cast<To>(s.v_forward);
            t.backward = s.backward;
            t.period = static_cast<To>(s.period);
            for (std::size_t f = 0; f < 2; ++f)
                for (const auto& iv : s.contacts[f]) {
                    // A phase just below 1 may round up to 1 in float: that is phase 0.
                    auto ph = [](From x) { const To y = static_cast<To>(x); return y >= To(1) ? To(0) : y; };
                    t.contacts[f].push_back({ph(iv.start), ph(iv.end)});
                }
            o.samples.push_back(t);
        }
        for (From c : d.coefficients) o.coefficients.push_back(static_cast<To>(c));
        for (From c : d.trends) o.trends.push_back(static_cast<To>(c));
        o.description = d.description;
        auto r = loco::motion_library<To>::create(std::move(o));
        LOCO_ASSERT(r.ok(), "convert_library: a valid library stays valid in the other scalar type");
        return std::move(r).value();
    }
}

// Loads LIB (any scalar) as Scalar. Prints the error and returns false on failure.
template <class Scalar>
bool load_as(const char* cmd, const std::string& path, loco::motion_library<Scalar>& out, int& status) {
    auto info = loco::peek_library(path);
    if (!info) {
        std::fprintf(stderr, "loco %s: %s\n", cmd, info.err().to_string().c_str());
        status = loco_cli::exit_usage;
        return false;
    }
    // The file's own scalar type (that of `zero`), converted to Scalar.
    const auto load = [&](auto zero) {
        auto l = loco::load_library<decltype(zero)>(path);
        if (!l) {
            std::fprintf(stderr, "loco %s: %s\n", cmd, l.err().to_string().c_str());
            status = loco_cli::exit_usage;
            return false;
        }
        out = convert_library<Scalar>(l.value());
        return true;
    };
    return info->scalar_size == 4 ? load(0.0f) : load(0.0);
}

// The control space of a library, with loco::control_space_options_for (signed_forward when it has backward samples).
template <class Scalar>
loco::result<loco::control_space<Scalar>> make_space(const loco::motion_library<Scalar>& lib) {
    return loco::control_space<Scalar>::build(lib, loco::control_space_options_for(lib));
}

bool write_outputs(const char* cmd, const loco::motion_library<double>& lib, const std::vector<const loco::motion_recording<double>*>& recs,
                   const std::vector<std::string>& bvh, const std::vector<std::string>& trace, const std::string& svg,
                   const loco::motion_svg_options& svg_opt) {
    for (std::size_t i = 0; i < recs.size(); ++i) {
        // OUT.glb / OUT.gltf: glTF 2.0 (io/gltf.hpp) on a floor; anything else: BVH.
        loco::gltf_options go;
        go.boxes = loco::gltf_stage<double>({recs[i]});
        if (i < bvh.size() && !bvh[i].empty())
            if (auto r = loco::is_gltf_path(bvh[i]) ? loco::write_recording_gltf(bvh[i], {recs[i]}, lib, go)
                                                    : loco::write_recording_bvh(bvh[i], *recs[i], lib);
                !r) {
                std::fprintf(stderr, "loco %s: %s\n", cmd, r.err().to_string().c_str());
                return false;
            }
        if (i < trace.size() && !trace[i].empty())
            if (auto r = loco::write_trace_csv(trace[i], *recs[i]); !r) {
                std::fprintf(stderr, "loco %s: %s\n", cmd, r.err().to_string().c_str());
                return false;
            }
    }
    if (!svg.empty())
        if (auto r = loco::write_motion_svg(svg, recs, lib, svg_opt); !r) {
            std::fprintf(stderr, "loco %s: %s\n", cmd, r.err().to_string().c_str());
            return false;
        }
    return true;
}

// The field of the comma-separated `s` that starts at `pos`: its text, and in `end` where the comma after it is
// (npos after the last field). True when the text is a finite number, written to `value`.
bool number_field(const std::string& s, std::size_t pos, std::string& text, std::size_t& end, double& value) {
    end = s.find(',', pos);
    text = s.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
    char* e = nullptr;
    value = std::strtod(text.c_str(), &e);
    return !text.empty() && *e == '\0' && std::isfinite(value);
}

// CMD.csv: header row, then t,v,omega,v_lateral rows (piecewise constant from each row's t, t non-decreasing).
loco::result<std::vector<lp::command>> read_commands(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return loco::make_error(loco::error_code::io_error, "cannot open '" + path + "'", path);
    std::string line;
    std::vector<lp::command> out;
    int n = 0;
    bool header = true;
    while (std::getline(in, line)) {
        ++n;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (line.find_first_not_of(" \t") == std::string::npos) continue;
        if (header) {
            header = false;
            continue;
        }
        double v[4];
        std::size_t pos = 0;
        for (int k = 0; k < 4; ++k) {
            std::string f;
            std::size_t end = 0;
            if (!number_field(line, pos, f, end, v[k]))
                return loco::make_error(loco::error_code::parse_error, "field " + std::to_string(k + 1) + " ('" + f + "') is not a finite number; rows are t,v,omega,v_lateral", path, n, static_cast<int>(pos) + 1);
            if ((k < 3) != (end != std::string::npos))
                return loco::make_error(loco::error_code::parse_error, "expected 4 comma-separated fields t,v,omega,v_lateral", path, n);
            pos = end + 1;
        }
        if (!out.empty() && v[0] < out.back().t)
            return loco::make_error(loco::error_code::parse_error, "t must not decrease", path, n, 1);
        out.push_back({v[0], v[1], v[2], v[3]});
    }
    if (out.empty()) return loco::make_error(loco::error_code::parse_error, "no command rows (after the header)", path);
    return out;
}

bool parse_pose(const std::string& s, loco::ground_pose<double>& g) {
    double a[3];
    std::size_t pos = 0;
    for (int k = 0; k < 3; ++k) {
        std::string f;
        std::size_t end = 0;
        if (!number_field(s, pos, f, end, a[k]) || ((k < 2) != (end != std::string::npos))) return false;
        pos = end + 1;
    }
    g = {a[0], a[1], a[2]};
    return true;
}

// Library for synth/follow/demo: LIB when given, else the built-in synthetic one.
bool library_for(const char* cmd, const std::string& path, loco::motion_library<double>& lib, int& status) {
    if (!path.empty()) return load_as<double>(cmd, path, lib, status);
    auto b = loco_cli::builtin_library();
    if (!b) {
        std::fprintf(stderr, "loco %s: %s\n", cmd, b.err().to_string().c_str());
        status = loco_cli::exit_failure;
        return false;
    }
    lib = std::move(b).value();
    return true;
}

// --foot-lock on|off (default on). Returns false (and sets status) for a bad value.
bool foot_lock_option(const char* cmd, const loco_cli::args& a, bool& on, int& status) {
    const std::string v = a.get("--foot-lock", "on");
    on = v == "on";
    if (v != "on" && v != "off") {
        status = loco_cli::usage_error(cmd, "--foot-lock takes on or off, got '" + v + "'");
        return false;
    }
    return true;
}

// Bounds of the walk length (one rule for synth, follow, demo): --fps in [10, 1000] like every loco command; at most
// one day of motion; at most 10^7 frames when the walk streams to disk (synth: memory stays bounded, the BVH grows
// ~0.8 KB a frame), 10^6 when it is kept in memory to the end (follow, demo, synth with --svg or a non-BVH output:
// about 1 KB a frame).
constexpr double k_min_fps = 10, k_max_fps = 1000;
constexpr double k_max_duration = 86400;  // s
constexpr double k_max_streamed_frames = 1e7, k_max_recorded_frames = 1e6;

std::string fps_problem(double fps) {
    if (fps >= k_min_fps && fps <= k_max_fps) return {};
    return "--fps must be in [10, 1000], got " + loco_cli::fmt(fps);
}
// Empty when `duration` s at `fps` is a walk the command can make; else the reason.
std::string length_problem(const char* what, double duration, double fps, double max_frames, const char* why) {
    if (!(duration > 0 && duration <= k_max_duration))
        return std::string(what) + " must be in (0, 86400] s, got " + loco_cli::fmt(duration);
    if (duration * fps > max_frames)
        return std::string(what) + " x fps = " + loco_cli::fmt(duration * fps) + " frames; at most " +
               loco_cli::fmt(max_frames) + " " + why;
    return {};
}

// What synth, follow, demo and bench-step walk with: a library, its control space (make_space) and the controller
// over both. The controller refers to the other two, so a walker stays where it was made.
template <class Scalar>
struct walker {
    loco::motion_library<Scalar> lib;
    std::optional<loco::control_space<Scalar>> space;
    std::optional<loco::foot_locked_controller<Scalar>> ctrl;

    walker() = default;
    walker(const walker&) = delete;
    walker& operator=(const walker&) = delete;

    // Builds the space and the controller over lib; with foot_lock, each step holds the stance feet in place with
    // two-bone IK (controller_options::foot_lock, runtime/foot_lock.hpp). Prints why and returns false when either
    // cannot be made.
    bool start(const char* cmd, loco::controller_options<Scalar> co, bool foot_lock) {
        auto s = make_space(lib);
        if (!s) {
            std::fprintf(stderr, "loco %s: %s\n", cmd, s.err().to_string().c_str());
            return false;
        }
        space.emplace(std::move(s).value());
        co.foot_lock.enabled = foot_lock;
        auto c = loco::foot_locked_controller<Scalar>::create(lib, *space, co);
        if (!c) {
            std::fprintf(stderr, "loco %s: foot lock: %s (--foot-lock off runs without it)\n", cmd, c.err().to_string().c_str());
            return false;
        }
        ctrl.emplace(std::move(c).value());
        return true;
    }
};

// The walker of synth and follow: LIB, their first argument, with the input filter unless --no-filter. Prints why,
// sets status and returns false on failure.
bool start_walker(const char* cmd, const loco_cli::args& a, bool foot_lock, walker<double>& w, int& status) {
    if (!load_as<double>(cmd, a.positional[0], w.lib, status)) return false;
    loco::controller_options<double> co;
    co.filter.enabled = !a.has("--no-filter");
    status = loco_cli::exit_failure;
    return w.start(cmd, co, foot_lock);
}

int run_synth(int argc, char** argv) {
    auto a = loco_cli::parse_args(argc, argv, {"--commands", "-o", "--fps", "--duration", "--trace", "--svg", "--foot-lock"}, {"--no-filter"});
    if (!a.error.empty()) return loco_cli::usage_error("synth", a.error);
    if (a.positional.size() != 1) return loco_cli::usage_error("synth", "expected one library file");
    if (!a.has("--commands") || !a.has("-o")) return loco_cli::usage_error("synth", "--commands CMD.csv and -o OUT.bvh are required");
    bool foot_lock = true;
    int fl_status = 0;
    if (!foot_lock_option("synth", a, foot_lock, fl_status)) return fl_status;
    const double fps = a.get_number("--fps", 60);
    if (!a.error.empty()) return loco_cli::usage_error("synth", a.error);
    if (const std::string p = fps_problem(fps); !p.empty()) return loco_cli::usage_error("synth", p);
    const double given_duration = a.get_number("--duration", 0);
    if (!a.error.empty()) return loco_cli::usage_error("synth", a.error);
    // A BVH output (and its trace) streams to disk frame by frame; the SVG needs every frame, and other output
    // formats are written from the whole recording, so those keep every frame in memory.
    const std::string out_path = a.get("-o");
    const bool bvh_out = out_path.size() >= 4 && (out_path.compare(out_path.size() - 4, 4, ".bvh") == 0 ||
                                                  out_path.compare(out_path.size() - 4, 4, ".BVH") == 0);
    const bool keep = a.has("--svg") || !bvh_out;
    const double max_frames = keep ? k_max_recorded_frames : k_max_streamed_frames;
    const char* why = keep ? "when every frame is kept in memory (--svg, or an output other than .bvh)"
                           : "(each frame is one BVH line)";
    if (a.has("--duration"))
        if (const std::string p = length_problem("--duration", given_duration, fps, max_frames, why); !p.empty())
            return loco_cli::usage_error("synth", p);
    auto cmds = read_commands(a.get("--commands"));
    if (!cmds) {
        std::fprintf(stderr, "loco synth: %s\n", cmds.err().to_string().c_str());
        return loco_cli::exit_usage;
    }
    const double duration = a.has("--duration") ? given_duration : cmds->back().t + 5.0;
    if (const std::string p = length_problem("the duration (last command row's t + 5)", duration, fps, max_frames, why); !p.empty())
        return loco_cli::usage_error("synth", p);
    const auto frames = static_cast<std::size_t>(std::floor(duration * fps + 0.5));
    if (frames == 0) return loco_cli::usage_error("synth", "--duration x --fps rounds to 0 frames");
    int status = 0;
    walker<double> w;
    if (!start_walker("synth", a, foot_lock, w, status)) return status;
    const loco::motion_library<double>& lib = w.lib;
    const loco::foot_locked_controller<double>& ctrl = *w.ctrl;
    loco::controller_context<double> ctx;
    ctrl.resize(ctx);
    loco::motion_recording<double> rec;
    rec.name = "synth";
    rec.frame_time = 1.0 / fps;
    loco::recording_stream_writer<double> stream;
    if (!keep)
        if (auto r = stream.open(lib, frames, rec.frame_time, a.get("-o"), a.get("--trace")); !r) {
            std::fprintf(stderr, "loco synth: %s\n", r.err().to_string().c_str());
            return loco_cli::exit_failure;
        }
    std::vector<double> row(lib.dof_count());
    loco::ground_pose<double> last{0, 0, 0};
    const bool signed_fw = w.space->parametrization() == loco::control_parametrization::signed_forward;
    for (std::size_t f = 0; f < frames; ++f) {
        const double t = static_cast<double>(f) / fps;
        const lp::command c = lp::command_at(cmds.value(), t);
        // (v, omega, v_l) rows; a signed_forward library takes v_f = sign(v) sqrt(max(v^2 - v_l^2, 0)).
        const double first = signed_fw ? std::copysign(lp::forward_speed({0, std::abs(c.v), 0, c.v_lateral}), c.v) : c.v;
        const std::array<double, 3> in{{first, c.omega, c.v_lateral}};
        if (keep) {
            loco::record_step(ctrl, ctx, 1.0 / fps, in, rec, t + 1.0 / fps);
            last = rec.frames.back().ground;
        } else {
            const auto fr = loco::step_frame(ctrl, ctx, 1.0 / fps, in, loco::span<double>(row), t + 1.0 / fps);
            if (auto r = stream.write_frame(fr, loco::span<const double>(row)); !r) {
                std::fprintf(stderr, "loco synth: %s\n", r.err().to_string().c_str());
                return loco_cli::exit_failure;
            }
            last = fr.ground;
        }
    }
    if (keep) {
        loco::motion_svg_options so;
        so.title = "loco synth";
        if (!write_outputs("synth", lib, {&rec}, {a.get("-o")}, {a.get("--trace")}, a.get("--svg"), so)) return loco_cli::exit_failure;
    } else if (auto r = stream.finish(); !r) {
        std::fprintf(stderr, "loco synth: %s\n", r.err().to_string().c_str());
        return loco_cli::exit_failure;
    }
    loco_cli::json_object j;
    j.add("output", a.get("-o")).add("frames", static_cast<unsigned long>(frames)).add("fps", fps);
    j.add("x", last.x).add("y", last.y).add("theta", last.theta);
    j.print();
    return loco_cli::exit_ok;
}

int run_follow(int argc, char** argv) {
    auto a = loco_cli::parse_args(argc, argv, {"--path", "-o", "--fps", "--trace", "--svg", "--start", "--extra", "--foot-lock"}, {"--no-feedback", "--no-filter"});
    if (!a.error.empty()) return loco_cli::usage_error("follow", a.error);
    if (a.positional.size() != 1) return loco_cli::usage_error("follow", "expected one library file");
    if (!a.has("--path") || !a.has("-o")) return loco_cli::usage_error("follow", "--path PATH.txt and -o OUT.bvh are required");
    bool foot_lock = true;
    int fl_status = 0;
    if (!foot_lock_option("follow", a, foot_lock, fl_status)) return fl_status;
    const double fps = a.get_number("--fps", 60), extra = a.get_number("--extra", 2.0);
    if (!a.error.empty()) return loco_cli::usage_error("follow", a.error);
    if (const std::string p = fps_problem(fps); !p.empty()) return loco_cli::usage_error("follow", p);
    if (!(extra >= 0 && extra <= k_max_duration)) return loco_cli::usage_error("follow", "--extra must be in [0, 86400] s");
    loco::ground_pose<double> start{0, 0, 0};
    if (a.has("--start") && !parse_pose(a.get("--start"), start)) return loco_cli::usage_error("follow", "--start needs x,y,theta");
    auto text = loco::read_text_file(a.get("--path"));
    if (!text) {
        std::fprintf(stderr, "loco follow: %s\n", text.err().to_string().c_str());
        return loco_cli::exit_usage;
    }
    auto segs = lp::parse_path(text.value(), a.get("--path"));
    if (!segs) {
        std::fprintf(stderr, "loco follow: %s\n", segs.err().to_string().c_str());
        return loco_cli::exit_usage;
    }
    int status = 0;
    walker<double> w;
    if (!start_walker("follow", a, foot_lock, w, status)) return status;
    const loco::motion_library<double>& lib = w.lib;
    const loco::foot_locked_controller<double>& ctrl = *w.ctrl;
    lp::scenario sc;
    sc.name = "follow";
    sc.agents.push_back({"walker", start, segs.value()});
    sc.duration = lp::segments_to_commands(segs.value()).value().back().t + extra;
    if (const std::string p = length_problem("the walk (path + --extra)", sc.duration, fps, k_max_recorded_frames,
                                             "(follow keeps every frame in memory)");
        !p.empty())
        return loco_cli::usage_error("follow", p);
    lp::scenario_run_options ro;
    ro.fps = fps;
    ro.feedback = !a.has("--no-feedback");
    auto run = lp::run_scenario(ctrl, sc, ro);
    if (!run) {
        std::fprintf(stderr, "loco follow: %s\n", run.err().to_string().c_str());
        return loco_cli::exit_failure;
    }
    auto& rec = run.value()[0];
    loco::motion_svg_options so;
    so.title = "loco follow " + a.get("--path");
    if (!write_outputs("follow", lib, {&rec}, {a.get("-o")}, {a.get("--trace")}, a.get("--svg"), so)) return loco_cli::exit_failure;
    const auto ref = lp::reference_trajectory(lp::segments_to_commands(segs.value()).value(), start);
    int clamped = 0;
    for (const auto& f : rec.frames) clamped += f.report.status == loco::locate_status::clamped;
    loco_cli::json_object j;
    j.add("output", a.get("-o")).add("frames", static_cast<unsigned long>(rec.frame_count()));
    j.add("x", rec.frames.back().ground.x).add("y", rec.frames.back().ground.y).add("theta", rec.frames.back().ground.theta);
    j.add("path_end_x", ref.pose.back().x).add("path_end_y", ref.pose.back().y).add("clamped_frames", clamped);
    j.print();
    return loco_cli::exit_ok;
}

int run_demo(int argc, char** argv) {
    auto a = loco_cli::parse_args(argc, argv, {"--out", "--library", "--fps", "--foot-lock"}, {});
    if (!a.error.empty()) return loco_cli::usage_error("demo", a.error);
    bool foot_lock = true;
    int fl_status = 0;
    if (!foot_lock_option("demo", a, foot_lock, fl_status)) return fl_status;
    if (!a.positional.empty()) return loco_cli::usage_error("demo", "unexpected argument '" + a.positional[0] + "'");
    const double fps = a.get_number("--fps", 60);
    if (!a.error.empty()) return loco_cli::usage_error("demo", a.error);
    if (const std::string p = fps_problem(fps); !p.empty()) return loco_cli::usage_error("demo", p);
    std::string out = a.get("--out", "loco-demo");
    ::mkdir(out.c_str(), 0777);
    struct stat st {};
    if (::stat(out.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) {
        std::fprintf(stderr, "loco demo: cannot create the output folder '%s'\n", out.c_str());
        return loco_cli::exit_failure;
    }
    int status = 0;
    walker<double> w;
    if (!library_for("demo", a.get("--library"), w.lib, status)) return status;
    if (!w.start("demo", {}, foot_lock)) return loco_cli::exit_failure;
    const loco::motion_library<double>& lib = w.lib;
    const loco::foot_locked_controller<double>& ctrl = *w.ctrl;
    const lp::scenario sc = lp::corridor_scenario();
    lp::scenario_run_options ro;
    ro.fps = fps;
    auto run = lp::run_scenario(ctrl, sc, ro);
    if (!run) {
        std::fprintf(stderr, "loco demo: %s\n", run.err().to_string().c_str());
        return loco_cli::exit_failure;
    }
    auto& recs = run.value();
    const std::string p = out + "/";
    loco::motion_svg_options so;
    so.title = "loco demo: corridor scenario (paper Fig. 12), library: " +
               (a.has("--library") ? a.get("--library") : std::string("built-in SYNTHETIC walker (not motion capture)"));
    so.walls = sc.walls;
    so.stick_interval = 1.0;
    if (!write_outputs("demo", lib, {&recs[0], &recs[1]}, {p + "A.bvh", p + "B.bvh"}, {p + "A_trace.csv", p + "B_trace.csv"},
                       p + "corridor.svg", so))
        return loco_cli::exit_failure;
    loco::gltf_options go;  // both walkers, the corridor's walls and a floor
    go.boxes = loco::gltf_stage<double>({&recs[0], &recs[1]}, sc.walls);
    auto walkers = loco::gltf_walkers_of<double>({&recs[0], &recs[1]}, lib);
    loco::status_result wr = walkers ? loco::write_gltf_file(p + "corridor.glb", walkers.value(), go) : walkers.err();
    if (wr) wr = loco::write_gltf_viewer(p + "corridor.html", walkers.value(), go, "loco demo: corridor");
    if (!wr) {
        std::fprintf(stderr, "loco demo: %s\n", wr.err().to_string().c_str());
        return loco_cli::exit_failure;
    }
    std::printf("loco demo: corridor scenario (paper Fig. 12), %zu frames at %g fps per walker\n", recs[0].frame_count(), fps);
    std::printf("library: %s\n", a.has("--library") ? a.get("--library").c_str()
                                                     : "built-in synthetic walker library (procedural motion, NOT motion capture)");
    for (const char* f : {"A.bvh", "B.bvh", "A_trace.csv", "B_trace.csv", "corridor.svg", "corridor.glb", "corridor.html"}) std::printf("wrote %s%s\n", p.c_str(), f);
    return loco_cli::exit_ok;
}

// walking: its library loaded.
template <class Scalar>
int bench_step(walker<Scalar>& walking, std::size_t agents, std::size_t steps, const char* scalar_name, const std::string& file,
               bool foot_lock, std::size_t threads) {
    if (!walking.start("bench-step", {}, foot_lock)) return loco_cli::exit_failure;
    const loco::motion_library<Scalar>& lib = walking.lib;
    const loco::control_space<Scalar>& space = *walking.space;
    const loco::foot_locked_controller<Scalar>& ctrl = *walking.ctrl;
    loco::crowd<Scalar, loco::dynamic_skeleton, loco::foot_lock<Scalar>> crowd(ctrl);
    crowd.resize(agents);
    // Smoothly drifting inputs inside the hull: each agent moves between two random samples' points.
    loco::splitmix64 rng(12345);
    std::vector<std::array<Scalar, 3>> a(agents), b(agents), in(agents);
    const std::size_t n = lib.sample_count();
    auto interior = [&](std::array<Scalar, 3>& p) {
        const auto& c0 = space.coordinates(static_cast<std::size_t>(rng.below(n)));
        const auto& c1 = space.coordinates(static_cast<std::size_t>(rng.below(n)));
        const auto& c2 = space.coordinates(static_cast<std::size_t>(rng.below(n)));
        const Scalar u = rng.uniform01<Scalar>(), v = (Scalar(1) - u) * rng.uniform01<Scalar>();
        for (std::size_t k = 0; k < 3; ++k) p[k] = u * c0[k] + v * c1[k] + (Scalar(1) - u - v) * c2[k];
    };
    for (std::size_t i = 0; i < agents; ++i) {
        interior(a[i]);
        interior(b[i]);
    }
    const Scalar dt = Scalar(1) / Scalar(60);
    std::vector<double> per_round, cpu_per_round;  // wall, and CPU time of the whole process (all threads)
    const std::size_t rounds = 7, per = std::max<std::size_t>(1, steps / rounds);
    std::size_t step_no = 0;
    loco_example::frame_pool pool(threads);  // part 0 on this thread, one worker per further thread
    for (std::size_t r = 0; r < rounds; ++r) {
        const auto t0 = std::chrono::steady_clock::now();
        const std::clock_t c0 = std::clock();
        for (std::size_t s = 0; s < per; ++s, ++step_no) {
            const Scalar w = Scalar(0.5) - Scalar(0.5) * std::cos(Scalar(0.01) * static_cast<Scalar>(step_no));
            for (std::size_t i = 0; i < agents; ++i)
                for (std::size_t k = 0; k < 3; ++k) in[i][k] = a[i][k] + w * (b[i][k] - a[i][k]);
            pool.run([&](std::size_t part, std::size_t parts) {
                crowd.step(crowd.partition(part, parts), dt, loco::span<const std::array<Scalar, 3>>(in));
            });
        }
        const auto t1 = std::chrono::steady_clock::now();
        const std::clock_t c1 = std::clock();
        per_round.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / static_cast<double>(per * agents));
        cpu_per_round.push_back(1e9 * static_cast<double>(c1 - c0) / CLOCKS_PER_SEC / static_cast<double>(per * agents));
    }
    std::sort(per_round.begin(), per_round.end());
    std::sort(cpu_per_round.begin(), cpu_per_round.end());
    loco_cli::json_object j;
    j.add("library", file).add("scalar", scalar_name).add("foot_lock", foot_lock ? "on" : "off");
    j.add("agents", static_cast<unsigned long>(agents)).add("threads", static_cast<unsigned long>(threads));
    j.add("steps", static_cast<unsigned long>(per * rounds)).add("samples", static_cast<unsigned long>(n));
    j.add("dofs", static_cast<unsigned long>(lib.dof_count())).add("harmonics", lib.harmonics());
    j.add("ns_per_agent_step_median", per_round[rounds / 2]).add("ns_per_agent_step_min", per_round.front());
    j.add("agent_steps_per_second", 1e9 / per_round[rounds / 2]);
    j.add("cpu_ns_per_agent_step_median", cpu_per_round[rounds / 2]);
    j.print();
    return loco_cli::exit_ok;
}

int run_bench_step(int argc, char** argv) {
    auto a = loco_cli::parse_args(argc, argv, {"--agents", "--steps", "--scalar", "--foot-lock", "--threads"}, {});
    if (!a.error.empty()) return loco_cli::usage_error("bench-step", a.error);
    const std::string fl = a.get("--foot-lock", "off");
    if (fl != "on" && fl != "off") return loco_cli::usage_error("bench-step", "--foot-lock takes on or off, got '" + fl + "'");
    if (a.positional.size() != 1) return loco_cli::usage_error("bench-step", "expected one library file");
    const double agents = a.get_number("--agents", 1000), steps = a.get_number("--steps", 700);
    const double threads = a.get_number("--threads", 1);
    const std::string scalar = a.get("--scalar", "float");
    // Each agent holds a controller context (a few KB): 10^5 agents stay well under a gigabyte.
    if (!a.error.empty() || !(agents >= 1 && agents <= 1e5) || !(steps >= 7 && steps <= 1e8) ||
        !(threads >= 1 && threads <= 256) || (scalar != "float" && scalar != "double"))
        return loco_cli::usage_error("bench-step", a.error.empty() ? "--agents in [1, 100000], --steps in [7, 10^8], --threads in [1, 256], --scalar float|double" : a.error);
    int status = 0;
    if (scalar == "float") {
        walker<float> w;
        if (!load_as<float>("bench-step", a.positional[0], w.lib, status)) return status;
        return bench_step(w, static_cast<std::size_t>(agents), static_cast<std::size_t>(steps), "float", a.positional[0], fl == "on",
                          static_cast<std::size_t>(threads));
    }
    walker<double> w;
    if (!load_as<double>("bench-step", a.positional[0], w.lib, status)) return status;
    return bench_step(w, static_cast<std::size_t>(agents), static_cast<std::size_t>(steps), "double", a.positional[0], fl == "on",
                      static_cast<std::size_t>(threads));
}

}  // namespace

LOCO_CLI_COMMAND("synth", "synth LIB --commands CMD.csv -o OUT.bvh|OUT.glb|OUT.gltf [--fps F] [--duration S] [--trace T.csv] [--svg S.svg]",
                 "synthesize motion from velocity commands with the reactive controller\n"
                 "  CMD.csv: a header row, then rows t,v,omega,v_lateral (s, m/s, rad/s, m/s), each held from its t on;\n"
                 "           v is the tangential speed (v < 0 walks backwards in a library with backward clips)\n"
                 "  -o OUT         the animation: BVH, or glTF 2.0 by extension (.glb binary; .gltf + .bin) on a floor\n"
                 "  --fps F        frame rate of the controller and of OUT (default 60)\n"
                 "  --duration S   length in seconds (default: the last row's t + 5)\n"
                 "  --trace T.csv  per-frame trace: t,phase,x,y,theta,v,omega,v_lateral,clamped,v_forward,period,status,cell,\n"
                 "                 sample0,weight0,...,sample3,weight3 (v, omega, v_lateral after the input filter;\n"
                 "                 v is v_forward in a library with backward clips)\n"
                 "  --svg S.svg    top view (path, footprints, stick figures) and side view\n"
                 "  --no-filter    turn the input filter (critically damped spring + rate limits) off\n"
                 "  --foot-lock on|off  hold stance feet with two-bone IK (runtime/foot_lock.hpp); default on\n"
                 "  prints one JSON line: output, frames, fps, final x, y, theta",
                 run_synth);

LOCO_CLI_COMMAND("follow", "follow LIB --path PATH.txt -o OUT.bvh|OUT.glb|OUT.gltf [--fps F] [--trace T.csv] [--svg S.svg] [--start x,y,theta]",
                 "walk a predefined path with feedback (planning/path.hpp)\n"
                 "  PATH.txt: one segment per line ('#' comments; angles in rad, or degrees with a d suffix):\n"
                 "    straight DISTANCE SPEED | arc RADIUS ANGLE SPEED (ANGLE > 0 left) | turn ANGLE RATE |\n"
                 "    side DISTANCE SPEED (> 0 left) | diagonal FORWARD LATERAL SPEED | stop DURATION\n"
                 "  --start x,y,theta  initial ground pose (default 0,0,0)   --extra S  seconds after the path (default 2)\n"
                 "  --no-feedback  play the open-loop commands               --no-filter  input filter off\n"
                 "  --foot-lock on|off  hold stance feet with two-bone IK; default on\n"
                 "  --trace, --svg as for synth; prints one JSON line with the final pose, the path end and clamped_frames",
                 run_follow);

LOCO_CLI_COMMAND("demo", "demo [--out DIR] [--library LIB] [--fps F] [--foot-lock on|off]",
                 "the corridor scenario (paper Fig. 12): A side-steps around B, who turns right out of a side corridor,\n"
                 "  stops to let A pass, and goes on; both synthesized by the controller from their commands\n"
                 "  writes DIR/A.bvh, DIR/B.bvh, DIR/A_trace.csv, DIR/B_trace.csv, DIR/corridor.svg (DIR default loco-demo)\n"
                 "  and DIR/corridor.glb (glTF 2.0: both walkers, the walls, a floor) with DIR/corridor.html, a viewer page\n"
                 "  that plays it from the file system (no network)\n"
                 "  --library LIB  use LIB instead of the built-in synthetic walker library\n"
                 "  --foot-lock on|off  hold stance feet with two-bone IK; default on",
                 run_demo);

LOCO_CLI_COMMAND("bench-step", "bench-step LIB [--agents N] [--steps M] [--threads T] [--scalar float|double] [--foot-lock on|off]",
                 "time controller steps of N agents (default 1000) for M steps (default 700) with smoothly drifting inputs\n"
                 "  inside the hull; --foot-lock on times the steps with controller_options::foot_lock (default off);\n"
                 "  --threads T splits each step's agents into T ranges (crowd::partition) on T threads (default 1);\n"
                 "  prints one JSON line with ns_per_agent_step_median (wall time, 7 rounds), agent_steps_per_second and\n"
                 "  cpu_ns_per_agent_step_median (CPU time of all threads per agent-step: the cost per core)",
                 run_bench_step);
