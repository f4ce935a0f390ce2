// `loco analyze`, `loco build`, `loco info`: the offline pipeline (issue 5) on the command line.
#include "bvh_flags.hpp"
#include "cli.hpp"

#include <loco/io/bvh.hpp>
#include <loco/io/library_io.hpp>
#include <loco/io/svg.hpp>
#include <loco/offline/cycle.hpp>
#include <loco/offline/library_builder.hpp>
#include <loco/offline/mirror.hpp>
#include <loco/offline/synthetic_library.hpp>
#include <loco/runtime/control_space.hpp>
#include <loco/runtime/motion_library.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <set>
#include <string>
#include <unistd.h>
#include <utility>
#include <vector>

namespace {

namespace off = loco::offline;

const char* const k_analyze_help =
    "detect gait cycles and measure the paper's velocities of BVH clips, one JSON object per line per cycle\n"
    "\n"
    "  --all-cycles     one line per complete cycle (left toe-off to left toe-off); default: one line per clip\n"
    "  --cycle C        which cycle stands for a clip: regular (default: gait timing closest to the clip's medians)\n"
    "                   or turning (the largest |omega|; what a turn clip is usually recorded for)\n"
    "  --t0 S --t1 S    use this cycle [t0, t1] (seconds) instead of detected ones\n"
    "  --units U        guess (default), m, cm, mm, in, cmu;   --tpose P  detect (default), keep, drop\n"
    "\n"
    "keys: file, t0, t1 (s from the file's first frame: frame i at i x frame time, also when a T-pose frame 0 is\n"
    "      dropped), period (s), v (m/s, tangential, >= 0), omega (rad/s, + = left), v_lateral (m/s, + = left),\n"
    "      v_forward (m/s, signed), pattern (line/arc), radius (m, null for a line), backward (v_forward < -0.05),\n"
    "      left_toe_off, right_toe_off (event times, s; null when unknown), warnings (list), and cycle (1-based),\n"
    "      cycles (complete cycles in the clip), selected (the default choice), reason (why it was chosen).\n"
    "      A clip that fails gives {\"file\", \"error\"}; exit status 2 for an unreadable file, 1 for no cycle.\n"
    "Velocities (DESIGN.md 3): mid-shoulder point P, shoulder heading theta_S; line or arc fitted to P (with\n"
    "periodic sway terms); omega = (theta_S(t1) - theta_S(t0)) / T; v_lateral = v sin(theta_T - theta_S) averaged.\n"
    "Events: toe-off = the toe joint's horizontal take-off (extrapolated to zero speed); heel strike = the ankle\n"
    "joint reaching its stance height; the ground is a plane fitted to the stance points.";

const char* const k_build_help =
    "build a motion library from BVH clips (or the synthetic walker's default set), one JSON row per sample\n"
    "\n"
    "  -o LIB           output library file (required)\n"
    "  --synthetic      use the SYNTHETIC walker's 68 clips (procedural motion, not motion capture)\n"
    "  --harmonics K    Fourier harmonics per channel (default 8)\n"
    "  --cycles C       all (default for BVH files): every complete cycle of every clip, but cycles too irregular\n"
    "                   to use (period more than 20 % off the clip's median, right toe-off more than 0.15 off phase\n"
    "                   0.5; each dropped with a warning); one: one cycle per clip, chosen by --cycle\n"
    "                   regular|turning as for analyze (the default for --synthetic, whose clips repeat one cycle)\n"
    "  --strict         a clip that cannot be used is an error (default: skipped with a warning)\n"
    "  --mirror M       on (default): each clip's left/right mirror is also a sample, named \"<clip> (mirror)\"\n"
    "                   (omega and v_lateral change sign); off: the clips only\n"
    "  --mirror-map F   left/right joint pairs, \"left right\" names per line ('#' comments), where names do not\n"
    "                   say it (Left/Right, _L/_R, L/R prefixes and the semantic map are recognised)\n"
    "  --register R     on (default): keytime registration, each cycle's right heel strike, right toe-off and left\n"
    "                   heel strike time-warped to the phases 0.05, 0.5, 0.55 before encoding, so that blends keep\n"
    "                   the legs and the contacts in step; off: every sample encoded in time phase\n"
    "  --standing S     derive (default): a library none of whose samples stands still gets a standing sample\n"
    "                   (both feet planted, velocities 0) derived from its slowest forward cycles, so that a\n"
    "                   command of 0 stops the walker (no JSON row; a line on stderr describes it); off: none\n"
    "  --scalar S       double (default) or float coefficients\n"
    "  --emit-header H  also write a C++ header with the library as constexpr data (namespace --namespace NS,\n"
    "                   default loco_library); include it and call NS::make_library(), no file I/O needed\n"
    "  --units U, --tpose P as for analyze\n"
    "\n"
    "Clips: every clip must have the same skeleton (else an error naming two of them). A clip without a complete\n"
    "cycle, or whose skeleton cannot be mapped (no pelvis, shoulders, ankles or toes; a pelvis without 3 position and\n"
    "3 rotation channels), is skipped with a warning naming the file and the reason (an error with --strict).\n"
    "The motion root is the pelvis; joints above it (a `root` carrier) are not blended. Nothing is written when the\n"
    "build fails (the files are written under temporary names and renamed).\n"
    "\n"
    "row keys: sample, name, file, t0, t1, period, v, omega, v_lateral, v_forward, backward, pattern,\n"
    "          fourier_rms_deg (K-harmonic series vs the closed cycle, joint rotation channels), fourier_max_deg,\n"
    "          closure_rms_deg (what closing the cycle changed), left_heel_strike_phase, right_toe_off_phase,\n"
    "          right_heel_strike_phase (the cycle's gait events, time phases after its left toe-off; null when\n"
    "          unknown), warnings. A progress line goes to stderr on a\n"
    "          terminal; warnings (\"loco build: warning: ...\") and a summary line go to stderr.";

const char* const k_info_help =
    "describe a motion library: a summary line, then one line per sample (JSON)\n"
    "\n"
    "  --svg OUT.svg    draw the control space in the paper's three views: perspective (v, omega, v_lateral),\n"
    "                   (omega, v) and (v_lateral, v) projections, with the triangulation's edges\n"
    "\n"
    "summary keys: file, description, scalar, format_version, samples, channels, harmonics, joints, dofs,\n"
    "              parametrization (speed = (v, omega, v_l); signed_forward when a sample walks backwards),\n"
    "              dimension (affine dimension of the control space), cells, edges\n"
    "sample keys:  sample, name, v, omega, v_lateral, v_forward, backward, period, contacts_left, contacts_right\n"
    "              (registered phase intervals [start, end), end < start wraps through 0), warp (the time warp's\n"
    "              knots [time phase, registered phase]; [] = identity)";

bool read_options(loco_cli::args& a, const char*, loco::bvh_read_options& opt, std::string& err) {
    return loco_cli::read_bvh_flags(a, opt, err);
}

bool cycle_choice(loco_cli::args& a, off::cycle_choice& c, std::string& err) {
    const std::string s = a.get("--cycle", "regular");
    if (s == "regular") c = off::cycle_choice::most_regular;
    else if (s == "turning") c = off::cycle_choice::most_turning;
    else {
        err = "--cycle must be regular or turning";
        return false;
    }
    return true;
}

double or_null(double t) { return t >= 0 ? t : std::nan(""); }

int run_analyze(int argc, char** argv) {
    loco_cli::args a = loco_cli::parse_args(argc, argv, {"--units", "--tpose", "--cycle", "--t0", "--t1"}, {"--all-cycles"});
    if (!a.error.empty()) return loco_cli::usage_error("analyze", a.error);
    if (a.positional.empty()) return loco_cli::usage_error("analyze", "needs at least one FILE");
    loco::bvh_read_options ropt;
    std::string err;
    off::analysis_options ao;
    if (!read_options(a, "analyze", ropt, err) || !cycle_choice(a, ao.choice, err)) return loco_cli::usage_error("analyze", err);
    ao.all_cycles = a.has("--all-cycles");
    if (a.has("--t0") != a.has("--t1")) return loco_cli::usage_error("analyze", "--t0 and --t1 go together");
    if (a.has("--t0")) {
        ao.user_range = true;
        ao.t0 = a.get_number("--t0", 0);
        ao.t1 = a.get_number("--t1", 0);
        if (!a.error.empty()) return loco_cli::usage_error("analyze", a.error);
    }
    int status = loco_cli::exit_ok;
    for (const std::string& file : a.positional) {
        loco::bvh_read_report rep;
        auto clip = loco::read_bvh_file(file, ropt, &rep);
        if (!clip) {
            loco_cli::json_object().add("file", file).add("error", clip.err().to_string()).print();
            status = loco_cli::exit_usage;
            continue;
        }
        const double first = rep.tpose_dropped ? clip->frame_time : 0.0;
        auto an = off::analyze_clip(*clip, file, first, ao);
        if (!an) {
            loco_cli::json_object().add("file", file).add("error", an.err().to_string()).print();
            if (status == loco_cli::exit_ok) status = loco_cli::exit_failure;
            continue;
        }
        for (std::size_t k = 0; k < an->cycles.size(); ++k) {
            const off::cycle_result& c = an->cycles[k];
            const off::cycle_velocities<double>& v = c.velocities;
            loco_cli::json_object o;
            o.add("file", file)
                .add("t0", c.cycle.t0)
                .add("t1", c.cycle.t1)
                .add("period", v.period)
                .add("v", v.v)
                .add("omega", v.omega)
                .add("v_lateral", v.v_lateral)
                .add("v_forward", v.v_forward)
                .add("pattern", off::to_string(v.pattern))
                .add("radius", v.radius)
                .add("backward", v.backward)
                .add("left_toe_off", or_null(c.left_toe_off))
                .add("right_toe_off", or_null(c.right_toe_off))
                .add("warnings", c.warnings)
                .add("cycle", static_cast<int>(c.cycle.index + 1))
                .add("cycles", static_cast<int>(c.cycle.user_given ? 1 : c.cycle.count))
                .add("selected", k == an->selected)
                .add("reason", k == an->selected ? c.cycle.reason : std::string());
            o.print();
        }
    }
    return status;
}

std::string basename_of(const std::string& p) {
    const auto s = p.find_last_of('/');
    return s == std::string::npos ? p : p.substr(s + 1);
}

void print_rows(const std::vector<off::sample_report>& reps, const std::vector<std::string>& files) {
    for (std::size_t i = 0; i < reps.size(); ++i) {
        const auto& r = reps[i];
        const auto& v = r.cycle.velocities;
        loco_cli::json_object o;
        o.add("sample", static_cast<int>(i))
            .add("name", r.name)
            .add("file", i < files.size() ? files[i] : std::string())
            .add("t0", r.cycle.cycle.t0)
            .add("t1", r.cycle.cycle.t1)
            .add("period", v.period)
            .add("v", v.v)
            .add("omega", v.omega)
            .add("v_lateral", v.v_lateral)
            .add("v_forward", v.v_forward)
            .add("backward", v.backward)
            .add("pattern", off::to_string(v.pattern))
            .add("fourier_rms_deg", r.fourier_rms_deg)
            .add("fourier_max_deg", r.fourier_max_deg)
            .add("closure_rms_deg", r.closure_rms_deg);
        // The cycle's gait events as time phases after its left toe-off (what keytime registration warps).
        const auto& c = r.cycle.cycle;
        const double ev[3] = {c.left_heel_strike, c.right_toe_off, c.right_heel_strike};
        const char* key[3] = {"left_heel_strike_phase", "right_toe_off_phase", "right_heel_strike_phase"};
        for (int k = 0; k < 3; ++k) {
            if (ev[k] >= 0 && c.period() > 0) o.add(key[k], (ev[k] - c.t0) / c.period());
            else o.raw(key[k], "null");
        }
        o.add("warnings", r.warnings);
        o.print();
    }
}

// The left/right mirror of a clip (offline/mirror.hpp), added as the sample(s) "<name> (mirror)".
struct mirror_setting {
    bool on = true;
    std::vector<off::mirror_pair> pairs;  // from --mirror-map
    std::string pairs_file;
};

template <class Scalar>
loco::result<std::vector<off::sample_report>> add_mirror(off::library_builder<Scalar>& b, const off::builder_clip& in,
                                                        const mirror_setting& ms) {
    auto map = off::make_mirror_map(in.clip->skeleton, ms.pairs, ms.pairs_file.empty() ? in.name : ms.pairs_file);
    if (!map) return map.err();
    auto mirrored = off::mirror_clip(*in.clip, *map, in.name);
    if (!mirrored) return mirrored.err();
    off::builder_clip m = in;
    m.name = in.name + " (mirror)";
    m.clip = &mirrored.value();
    return b.add(m);
}

// The synthetic walker's default set, each clip followed by its mirror (build_synthetic_library without mirrors).
template <class Scalar>
loco::result<loco::motion_library<Scalar>> build_synthetic_mirrored(
    off::builder_options bo, const mirror_setting& ms, std::vector<off::sample_report>& reps,
    const std::function<void(std::size_t, std::size_t, const std::string&)>& progress) {
    if (bo.description.empty())
        bo.description = std::string(off::synthetic_library_description()) + "; each with its left/right mirror";
    off::library_builder<Scalar> b(bo);
    const std::vector<off::synthetic_spec> specs = off::default_synthetic_set();
    for (std::size_t i = 0; i < specs.size(); ++i) {
        progress(i, specs.size(), specs[i].name);
        auto c = off::synthesize_walk(specs[i].command, specs[i].name);
        if (!c) return c.err();
        off::builder_clip in;
        in.name = specs[i].name;
        in.clip = &c->clip;
        if (c->standing) {  // no gait events: one nominal period from t = 0
            in.has_cycle = true;
            in.t0 = 0;
            in.t1 = c->period;
        }
        for (int pass = 0; pass < 2; ++pass) {
            auto r = pass == 0 ? b.add(in) : add_mirror(b, in, ms);
            if (!r) return r.err();
            reps.insert(reps.end(), r->begin(), r->end());
        }
    }
    progress(specs.size(), specs.size(), {});
    return b.finish();
}

template <class Scalar>
int build_and_save(loco_cli::args& a, const off::builder_options& bo, bool synthetic,
                   const loco::bvh_read_options& ropt, const mirror_setting& ms) {
    const bool tty = isatty(fileno(stderr)) != 0;
    auto progress = [&](std::size_t done, std::size_t total, const std::string& name) {
        if (!tty) return;
        if (done < total)
            std::fprintf(stderr, "\r\033[K[%zu/%zu] %s", done + 1, total, name.c_str());
        else
            std::fprintf(stderr, "\r\033[K");
        std::fflush(stderr);
    };
    std::vector<off::sample_report> reps;
    std::vector<std::string> files;
    loco::result<loco::motion_library<Scalar>> lib = loco::make_error(loco::error_code::invalid_argument, "nothing built");
    if (synthetic) {
        lib = ms.on ? build_synthetic_mirrored<Scalar>(bo, ms, reps, progress)
                    : off::build_synthetic_library<Scalar>(bo, &reps, progress);
        files.assign(reps.size(), "(synthetic)");
    } else {
        off::library_builder<Scalar> b(bo);
        const bool strict = a.has("--strict");
        const std::size_t n = a.positional.size();
        std::size_t used = 0;
        for (std::size_t i = 0; i < n; ++i) {
            const std::string& file = a.positional[i];
            progress(i, n, basename_of(file));
            loco::bvh_read_report rep;
            auto clip = loco::read_bvh_file(file, ropt, &rep);
            if (!clip) {
                progress(n, n, {});
                std::fprintf(stderr, "loco build: %s\n", clip.err().to_string().c_str());
                return loco_cli::exit_usage;
            }
            off::builder_clip in;
            in.name = basename_of(file);
            in.clip = &clip.value();
            in.first_time = rep.tpose_dropped ? clip->frame_time : 0.0;
            auto r = b.add(in);
            if (!r) {
                // Clips with different skeletons cannot share a library: always an error (it names both clips).
                if (strict || r.err().code == loco::error_code::mismatch) {
                    progress(n, n, {});
                    std::fprintf(stderr, "loco build: %s\n", r.err().to_string().c_str());
                    return loco_cli::exit_failure;
                }
                std::fprintf(stderr, "%sloco build: warning: skipped %s: %s\n", tty ? "\r\033[K" : "", file.c_str(),
                             r.err().message.c_str());
                continue;
            }
            ++used;
            for (auto& s : *r) {
                reps.push_back(std::move(s));
                files.push_back(file);
            }
            if (ms.on) {
                auto m = add_mirror(b, in, ms);
                if (!m) {
                    if (strict) {
                        progress(n, n, {});
                        std::fprintf(stderr, "loco build: %s (or --mirror off)\n", m.err().to_string().c_str());
                        return loco_cli::exit_failure;
                    }
                    std::fprintf(stderr, "%sloco build: warning: no mirror of %s: %s\n", tty ? "\r\033[K" : "",
                                 file.c_str(), m.err().message.c_str());
                    m = std::vector<off::sample_report>{};
                }
                for (auto& s : *m) {
                    reps.push_back(std::move(s));
                    files.push_back(file);
                }
            }
        }
        progress(n, n, {});
        for (const std::string& w : b.warnings()) std::fprintf(stderr, "loco build: warning: %s\n", w.c_str());
        const std::size_t warned = b.warnings().size();
        if (used == 0) {
            std::fprintf(stderr, "loco build: none of the %zu clip(s) could be used (see the warnings above)\n", n);
            return loco_cli::exit_failure;
        }
        lib = b.finish();
        for (std::size_t k = warned; k < b.warnings().size(); ++k)
            std::fprintf(stderr, "loco build: warning: %s\n", b.warnings()[k].c_str());
        if (const auto& st = b.standing()) {
            std::string names;
            for (const std::string& s : st->sources) names += (names.empty() ? "" : ", ") + s;
            std::fprintf(stderr,
                         "loco build: standing sample derived from %zu cycle(s) (%s): period %.3f s, step width %.3f m, "
                         "(hips %.3f m, walk up to %.3f m), ankle height error %.4f/%.4f m, toe %.4f/%.4f m, torso tilt %.1f deg\n",
                         st->sources.size(), names.c_str(), st->period, st->step_width, st->hip_width, st->walk_width, st->ankle_height_error[0],
                         st->ankle_height_error[1], st->toe_height_error[0], st->toe_height_error[1], st->torso_tilt_deg);
        }
    }
    print_rows(reps, files);
    // Written under temporary names, renamed once everything is written: a failed build leaves no file behind.
    const std::string out = a.get("-o");
    const std::string suffix = ".tmp" + std::to_string(static_cast<long>(getpid()));
    const std::string header = a.get("--emit-header");
    auto fail = [&](const std::string& msg) {
        std::remove((out + suffix).c_str());
        if (!header.empty()) std::remove((header + suffix).c_str());
        std::fprintf(stderr, "loco build: %s\n", msg.c_str());
        return loco_cli::exit_failure;
    };
    if (auto st = loco::save_library(*lib, out + suffix); !st) return fail(st.err().to_string());
    if (!header.empty()) {
        const std::string ns = a.get("--namespace", "loco_library");
        if (auto st = loco::save_library_header(*lib, header + suffix, ns); !st) return fail(st.err().to_string());
    }
    if (std::rename((out + suffix).c_str(), out.c_str()) != 0) return fail("cannot write " + out);
    if (!header.empty() && std::rename((header + suffix).c_str(), header.c_str()) != 0) {
        std::remove(out.c_str());
        return fail("cannot write " + header);
    }
    std::fprintf(stderr, "loco build: wrote %s: %zu samples, %zu channels, K = %d, %s%s\n", out.c_str(), lib->sample_count(),
                 lib->channel_count(), lib->harmonics(), sizeof(Scalar) == 4 ? "float" : "double",
                 synthetic ? " (SYNTHETIC walker, not motion capture)" : "");
    return loco_cli::exit_ok;
}

int run_build(int argc, char** argv) {
    loco_cli::args a = loco_cli::parse_args(argc, argv,
                                            {"-o", "--harmonics", "--cycle", "--cycles", "--scalar", "--emit-header",
                                             "--namespace", "--units", "--tpose", "--mirror", "--mirror-map",
                                             "--register", "--standing"},
                                            {"--synthetic", "--strict"});
    if (!a.error.empty()) return loco_cli::usage_error("build", a.error);
    if (!a.has("-o")) return loco_cli::usage_error("build", "-o LIB is required");
    const bool synthetic = a.has("--synthetic");
    if (synthetic == !a.positional.empty())
        return loco_cli::usage_error("build", "give BVH files or --synthetic (not both)");
    off::builder_options bo;
    const double k = a.get_number("--harmonics", 8);
    if (!a.error.empty()) return loco_cli::usage_error("build", a.error);
    if (k != std::floor(k) || k < 0 || k > loco::max_harmonics)
        return loco_cli::usage_error("build", "--harmonics must be an integer in [0, " + std::to_string(loco::max_harmonics) + "]");
    bo.harmonics = static_cast<int>(k);
    const std::string cycles = a.get("--cycles", synthetic ? "one" : "all");
    if (cycles != "all" && cycles != "one") return loco_cli::usage_error("build", "--cycles must be all or one");
    bo.all_cycles = cycles == "all";
    const std::string reg = a.get("--register", "on");
    if (reg != "on" && reg != "off") return loco_cli::usage_error("build", "--register must be on or off");
    bo.register_events = reg == "on";
    const std::string standing = a.get("--standing", "derive");
    if (standing != "derive" && standing != "off") return loco_cli::usage_error("build", "--standing must be derive or off");
    bo.derive_standing = standing == "derive";
    std::string err;
    loco::bvh_read_options ropt;
    if (!cycle_choice(a, bo.choice, err) || !read_options(a, "build", ropt, err)) return loco_cli::usage_error("build", err);
    if (!synthetic) bo.description = "built by loco build from " + std::to_string(a.positional.size()) + " BVH clip(s)";
    mirror_setting ms;
    const std::string mirror = a.get("--mirror", "on");
    if (mirror != "on" && mirror != "off") return loco_cli::usage_error("build", "--mirror must be on or off");
    ms.on = mirror == "on";
    if (a.has("--mirror-map")) {
        ms.pairs_file = a.get("--mirror-map");
        auto pairs = off::read_mirror_pairs(ms.pairs_file);
        if (!pairs) return loco_cli::usage_error("build", pairs.err().to_string());
        ms.pairs = std::move(*pairs);
    }
    const std::string scalar = a.get("--scalar", "double");
    if (scalar == "double") return build_and_save<double>(a, bo, synthetic, ropt, ms);
    if (scalar == "float") return build_and_save<float>(a, bo, synthetic, ropt, ms);
    return loco_cli::usage_error("build", "--scalar must be float or double");
}

// The three views of the control space (paper Fig. 3-like): perspective, (omega, v), (v_lateral, v).
template <class Scalar>
std::string control_space_svg(const loco::motion_library<Scalar>& lib, const loco::control_space<Scalar>& cs,
                              const std::vector<std::pair<int, int>>& edges, const std::string& title) {
    const std::size_t n = cs.sample_count();
    std::array<double, 3> lo{{1e300, 1e300, 1e300}}, hi{{-1e300, -1e300, -1e300}};
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t a = 0; a < 3; ++a) {
            lo[a] = std::min(lo[a], static_cast<double>(cs.coordinates(i)[a]));
            hi[a] = std::max(hi[a], static_cast<double>(cs.coordinates(i)[a]));
        }
    auto norm = [&](std::size_t i, std::size_t a) {
        const double span = hi[a] - lo[a];
        return span > 0 ? (static_cast<double>(cs.coordinates(i)[a]) - lo[a]) / span : 0.5;
    };
    // Panel p maps its 2D point into [p * 1.3, p * 1.3 + 1] x [0, 1].
    const double yaw = 0.6, pitch = 0.45, dist = 3.5;
    auto perspective = [&](std::size_t i) {
        const double x = norm(i, 1) - 0.5, y = norm(i, 2) - 0.5, z = norm(i, 0) - 0.5;  // omega, v_l, v (up)
        const double xr = std::cos(yaw) * x - std::sin(yaw) * y, yr = std::sin(yaw) * x + std::cos(yaw) * y;
        const double yd = std::cos(pitch) * yr - std::sin(pitch) * z, zd = std::sin(pitch) * yr + std::cos(pitch) * z;
        const double s = dist / (dist + yd);
        return std::make_pair(0.5 + 0.8 * s * xr, 0.5 + 0.8 * s * zd);
    };
    auto view = [&](int p, std::size_t i) -> std::pair<double, double> {
        if (p == 0) return perspective(i);
        if (p == 1) return {norm(i, 1), norm(i, 0)};
        return {norm(i, 2), norm(i, 0)};
    };
    loco::svg::canvas c(-0.15, -0.25, 3 * 1.3 - 0.15, 1.2, 1500, 20);
    c.page_text(20, 24, title, 15);
    const char* const axis_x[3] = {"perspective (omega, v_lateral, v up)", "omega (rad/s)", "v_lateral (m/s)"};
    const std::size_t ax[3] = {1, 1, 2};
    const char* vname = cs.parametrization() == loco::control_parametrization::speed ? "v (m/s)" : "v_forward (m/s)";
    for (int p = 0; p < 3; ++p) {
        const double ox = 1.3 * p;
        loco::svg::style frame;
        frame.stroke = "#bbb";
        c.polygon({{ox, 0}, {ox + 1, 0}, {ox + 1, 1}, {ox, 1}}, frame);
        c.text(ox + 0.5, -0.1, axis_x[p], 13, "#222", "middle");
        if (p > 0) {
            char b[64];
            std::snprintf(b, sizeof b, "%.2f", lo[ax[p]]);
            c.text(ox, -0.05, b, 10, "#666", "start");
            std::snprintf(b, sizeof b, "%.2f", hi[ax[p]]);
            c.text(ox + 1, -0.05, b, 10, "#666", "end");
            std::snprintf(b, sizeof b, "%s %.2f..%.2f", vname, lo[0], hi[0]);
            c.text(ox + 0.02, 1.04, b, 10, "#666", "start");
        }
        loco::svg::style es;
        es.stroke = "#4a7ab5";
        es.stroke_width = 0.7;
        es.opacity = 0.6;
        for (const auto& e : edges) {
            const auto pa = view(p, static_cast<std::size_t>(e.first)), pb = view(p, static_cast<std::size_t>(e.second));
            c.line(ox + pa.first, pa.second, ox + pb.first, pb.second, es);
        }
        for (std::size_t i = 0; i < n; ++i) {
            const auto q = view(p, i);
            loco::svg::style ps;
            ps.stroke = "none";
            ps.fill = lib.sample(i).backward ? "#c0392b" : "#222";
            c.circle(ox + q.first, q.second, 3, ps);
        }
    }
    return c.str();
}

template <class Scalar>
int info_as(const std::string& file, const loco::library_file_info& fi, const std::string& svg_out) {
    auto lib = loco::load_library<Scalar>(file);
    if (!lib) {
        loco_cli::json_object().add("file", file).add("error", lib.err().to_string()).print();
        return loco_cli::exit_usage;
    }
    const loco::control_space_options<Scalar> co = loco::control_space_options_for(*lib);
    const bool any_backward = co.parametrization == loco::control_parametrization::signed_forward;
    auto cs = loco::control_space<Scalar>::build(*lib, co);
    std::set<std::pair<int, int>> edge_set;
    int dimension = -1;
    std::size_t cells = 0;
    std::string cs_error;
    if (cs) {
        const auto& tri = cs->triangulation();
        dimension = tri.dimension();
        cells = tri.cell_count();
        for (std::size_t k = 0; k < cells; ++k) {
            const auto v = tri.cell_vertices(k);
            for (int i = 0; i <= dimension; ++i)
                for (int j = i + 1; j <= dimension; ++j) {
                    int a = v[static_cast<std::size_t>(i)], b = v[static_cast<std::size_t>(j)];
                    if (a < 0 || b < 0) continue;
                    if (a > b) std::swap(a, b);
                    edge_set.insert({a, b});
                }
        }
    } else {
        cs_error = cs.err().to_string();
    }
    const auto& d = lib->data();
    loco_cli::json_object o;
    o.add("file", file)
        .add("description", d.description)
        .add("scalar", sizeof(Scalar) == 4 ? "float" : "double")
        .add("format_version", static_cast<int>(fi.version))
        .add("samples", static_cast<int>(lib->sample_count()))
        .add("channels", static_cast<int>(lib->channel_count()))
        .add("harmonics", lib->harmonics())
        .add("joints", static_cast<int>(d.skeleton.joint_names.size()))
        .add("dofs", static_cast<int>(d.skeleton.dof_count))
        .add("parametrization", any_backward ? "signed_forward" : "speed")
        .add("dimension", dimension)
        .add("cells", static_cast<int>(cells))
        .add("edges", static_cast<int>(edge_set.size()));
    if (!cs_error.empty()) o.add("control_space_error", cs_error);
    o.print();
    auto intervals = [](const std::vector<loco::phase_interval<Scalar>>& v) {
        std::string s = "[";
        for (std::size_t i = 0; i < v.size(); ++i)
            s += (i ? ",[" : "[") + loco_cli::fmt(static_cast<double>(v[i].start)) + "," +
                 loco_cli::fmt(static_cast<double>(v[i].end)) + "]";
        return s + "]";
    };
    for (std::size_t i = 0; i < lib->sample_count(); ++i) {
        const auto& s = lib->sample(i);
        loco_cli::json_object r;
        r.add("sample", static_cast<int>(i))
            .add("name", s.name)
            .add("v", static_cast<double>(s.v))
            .add("omega", static_cast<double>(s.omega))
            .add("v_lateral", static_cast<double>(s.v_lateral))
            .add("v_forward", static_cast<double>(s.v_forward))
            .add("backward", s.backward)
            .add("period", static_cast<double>(s.period))
            .raw("contacts_left", intervals(s.contacts[0]))
            .raw("contacts_right", intervals(s.contacts[1]));
        std::string w = "[";
        for (std::size_t k = 0; k < s.warp.size(); ++k)
            w += (k ? ",[" : "[") + loco_cli::fmt(static_cast<double>(s.warp[k].time)) + "," +
                 loco_cli::fmt(static_cast<double>(s.warp[k].registered)) + "]";
        r.raw("warp", w + "]");
        r.print();
    }
    if (!svg_out.empty()) {
        if (!cs) {
            std::fprintf(stderr, "loco info: no control space to draw: %s\n", cs_error.c_str());
            return loco_cli::exit_failure;
        }
        const std::vector<std::pair<int, int>> edges(edge_set.begin(), edge_set.end());
        std::string title = basename_of(file) + ": " + std::to_string(lib->sample_count()) + " samples, dimension " +
                            std::to_string(dimension) + ", " + std::to_string(edges.size()) + " edges";
        if (d.description.find("SYNTHETIC") != std::string::npos) title += " (synthetic walker)";
        const std::string text = control_space_svg(*lib, *cs, edges, title);
        std::FILE* f = std::fopen(svg_out.c_str(), "wb");
        if (!f || std::fwrite(text.data(), 1, text.size(), f) != text.size()) {
            if (f) std::fclose(f);
            std::fprintf(stderr, "loco info: cannot write %s\n", svg_out.c_str());
            return loco_cli::exit_failure;
        }
        std::fclose(f);
    }
    return loco_cli::exit_ok;
}

int run_info(int argc, char** argv) {
    loco_cli::args a = loco_cli::parse_args(argc, argv, {"--svg"});
    if (!a.error.empty()) return loco_cli::usage_error("info", a.error);
    if (a.positional.size() != 1) return loco_cli::usage_error("info", "needs one LIB file");
    const std::string file = a.positional[0];
    auto fi = loco::peek_library(file);
    if (!fi) {
        loco_cli::json_object().add("file", file).add("error", fi.err().to_string()).print();
        return loco_cli::exit_usage;
    }
    return fi->scalar_size == 4 ? info_as<float>(file, *fi, a.get("--svg")) : info_as<double>(file, *fi, a.get("--svg"));
}

}  // namespace

LOCO_CLI_COMMAND("analyze", "analyze FILE... [--all-cycles]", k_analyze_help, run_analyze);
LOCO_CLI_COMMAND("build", "build -o LIB (FILE... | --synthetic) [--cycles all|one] [--strict] [--harmonics K]", k_build_help,
                 run_build);
LOCO_CLI_COMMAND("info", "info LIB [--svg OUT.svg]", k_info_help, run_info);
