// loco quality: the motion-quality measures of offline/quality_measures.hpp on raw clips and on the library's output
// for the standard command scripts, side by side, graded by the targets of offline/quality.hpp; leave-one-out
// fidelity on request. The tool only prints: the rules and targets are the library's.
#include "builtin_library.hpp"
#include "cli.hpp"

#include <loco/io/bvh.hpp>
#include <loco/io/library_io.hpp>
#include <loco/io/motion_output.hpp>
#include <loco/offline/quality.hpp>
#include <loco/offline/synthetic_walker.hpp>
#include <loco/runtime/control_space.hpp>
#include <loco/planning/scenarios.hpp>
#include <loco/runtime/controller.hpp>
#include <loco/runtime/foot_lock.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <vector>

namespace {

namespace off = loco::offline;

const char* const k_quality_help =
    "measure motion quality: raw clips and a library's output side by side, graded by the library's rules\n"
    "(the raw clips are the baseline; the output is the library's walk along command scripts; the rules and targets\n"
    "are offline/quality.hpp's; every measure is defined in docs/quality.md)\n"
    "  LIB              a library file (loco build -o LIB ...); without LIB (only CLIPS) the clips are measured alone\n"
    "  CLIPS...         BVH files (*.bvh): the raw clips whose figures are the baseline (with --synthetic and no\n"
    "                   CLIPS: the synthetic walker's 67 walking clips)\n"
    "  --synthetic      use the built-in synthetic walker library (procedural motion, not motion capture)\n"
    "  --scripts LIST   comma-separated script names, or all (default): straight_0.8, straight_1.0, straight_1.4,\n"
    "                   curve_left_r2_1.0, curve_right_r1.5_0.8, diagonal_left_0.9, diagonal_right_0.9,\n"
    "                   backward_1.0 (libraries with backward samples), mixed, stop_and_go, corridor (agents A, B)\n"
    "  --fps F          controller steps per second (default 60)\n"
    "  --foot-lock on|off  hold the stance feet with the foot lock (default on)\n"
    "  --per-clip       a row per raw clip (default: the clips' summary only)\n"
    "  --loo            also leave-one-out fidelity: each sample rebuilt from the others (its own clip and mirror\n"
    "                   left out) vs the nearest remaining sample; RMS of pelvis-relative joint positions, cm\n"
    "  --table OUT.md   write the Markdown tables to OUT.md and print JSON lines on stdout (default: the tables\n"
    "                   on stdout, nothing written)\n"
    "  --svg DIR        also draw each script's output (top view with footprints and stick figures, side view)\n"
    "                   as DIR/SCRIPT.svg; DIR must exist\n"
    "  --json           JSON lines on stdout instead of the tables\n"
    "  --check          exit 1 when a rule fails on a script\n"
    "measures, per motion: skating (cm/s, left / right / both: toe displacement weighted by 2 - 2^(h/3.3 cm)),\n"
    "  stances per gait cycle and duty factor per foot over the walking spans, standstill time, torso tilt p99 / max\n"
    "  (deg), ankle reach max (leg lengths), pop frames, velocity tracking (cycles within target of the command)\n"
    "rules (offline/quality.hpp): stances 1 per cycle +-1 per foot; duty 0.5-0.8; tilt p99 <= raw max + 3 deg;\n"
    "  reach <= raw max + 0.05; skating <= raw median; tracking within 5 % or 0.05 (commands inside the hull); 0 pops\n"
    "JSON keys: measure (baseline, targets, motion, leave_one_out, leave_one_out_sample), kind (raw or output),\n"
    "  name, script, agent, foot_lock, skating_cm_s, skating_left_cm_s, skating_right_cm_s, cycles, stances_left,\n"
    "  stances_right, stances_per_cycle_left/right, duty_left/right, walking_s, standstill_s, tilt_p99_deg,\n"
    "  tilt_max_deg, reach_max, reach_p99, pop_frames, max_turn_deg (largest joint turn between frames),\n"
    "  max_turn_joint, max_turn_frame, tracked_cycles, tracked_inside (command inside the hull), tracked_passed\n"
    "  (of those), worst_v, worst_omega, worst_v_lateral (largest |error| inside the hull), pass, failed (rule\n"
    "  names); leave-one-out: samples, inside, phases, error_cm, baseline_cm, improvement, shifted_error_cm\n"
    "  (error_cm at the best phase shift within 1/8 cycle), weight_square (mean sum of squared weights), outside;\n"
    "  per sample: name, clip, left_out, inside, nearest, error_cm, baseline_cm, shifted_error_cm, best_shift\n"
    "  (in 1/phases), weight_square, blend (the samples blended), weights\n";

std::string num(double v, int digits = 2) {
    char b[48];
    std::snprintf(b, sizeof b, "%.*f", digits, v);
    return b;
}

struct measured {
    off::motion_measures m;
    std::string script, agent;
    std::vector<off::rule_result> rules;
};

// Largest |error| per component over the cycles whose command is inside the hull.
std::array<double, 3> worst_error(const off::motion_measures& m) {
    std::array<double, 3> w{{0, 0, 0}};
    for (const auto& c : m.tracking)
        if (c.inside_hull)
            for (std::size_t a = 0; a < 3; ++a) w[a] = std::max(w[a], std::abs(c.error[a]));
    return w;
}

loco_cli::json_object motion_json(const measured& x, const char* kind, const char* lock) {
    const auto& m = x.m;
    loco_cli::json_object o;
    o.add("measure", "motion").add("kind", kind).add("name", m.name);
    if (!x.script.empty()) o.add("script", x.script);
    if (!x.agent.empty()) o.add("agent", x.agent);
    if (lock) o.add("foot_lock", lock);
    o.add("skating_cm_s", m.skating.overall).add("skating_left_cm_s", m.skating.foot[0]).add("skating_right_cm_s", m.skating.foot[1]);
    o.add("cycles", static_cast<unsigned long>(m.gait.cycles))
        .add("stances_left", static_cast<unsigned long>(m.gait.foot[0].stances))
        .add("stances_right", static_cast<unsigned long>(m.gait.foot[1].stances))
        .add("stances_per_cycle_left", m.gait.foot[0].stances_per_cycle)
        .add("stances_per_cycle_right", m.gait.foot[1].stances_per_cycle)
        .add("duty_left", m.gait.foot[0].duty)
        .add("duty_right", m.gait.foot[1].duty)
        .add("walking_s", m.gait.walking_time)
        .add("standstill_s", m.gait.standstill_time);
    o.add("tilt_p99_deg", m.posture.tilt_p99_deg).add("tilt_max_deg", m.posture.tilt_max_deg).add("reach_max", m.posture.reach_max).add(
        "reach_p99", m.posture.reach_p99);
    o.add("pop_frames", static_cast<unsigned long>(m.pops.frames)).add("max_turn_deg", m.pops.max_turn_deg).add(
        "max_turn_joint", m.pops.worst_joint).add("max_turn_frame", static_cast<unsigned long>(m.pops.worst_frame));
    if (m.tracked) {
        const off::tracking_tally t = off::tally_tracking(m);
        const auto w = worst_error(m);
        o.add("tracked_cycles", static_cast<unsigned long>(m.tracking.size())).add("tracked_inside", static_cast<unsigned long>(t.inside)).add(
            "tracked_passed", static_cast<unsigned long>(t.passed));
        o.add("worst_v", w[0]).add("worst_omega", w[1]).add("worst_v_lateral", w[2]);
    }
    if (!x.rules.empty()) {
        std::vector<std::string> failed;
        for (const auto& r : x.rules)
            if (!r.pass) failed.push_back(off::to_string(r.rule));
        o.add("pass", failed.empty()).add("failed", failed);
    }
    return o;
}

// One Markdown row: motion | skating | stances/cycle | duty | standstill | tilt | reach | pops | tracking | met.
std::string md_row(const std::string& label, const off::motion_measures& m, const std::vector<off::rule_result>& rules) {
    std::string met = "-";
    if (!rules.empty()) {
        std::string f;
        for (const auto& r : rules)
            if (!r.pass) f += (f.empty() ? "" : ", ") + std::string(off::to_string(r.rule));
        met = f.empty() ? "yes" : "NO: " + f;
    }
    std::string tracking = "-";
    if (m.tracked && !m.tracking.empty()) {
        const auto [inside, passed] = off::tally_tracking(m);
        const auto w = worst_error(m);
        if (inside == 0)
            tracking = std::to_string(m.tracking.size()) + " cycles, command outside the hull";
        else
            tracking = std::to_string(passed) + "/" + std::to_string(inside) + " (worst " + num(w[0], 3) + " / " +
                       num(w[1], 3) + " / " + num(w[2], 3) + ")";
        if (inside > 0 && inside < m.tracking.size())
            tracking += ", " + std::to_string(m.tracking.size() - inside) + " outside the hull";
    } else if (m.tracked) {
        tracking = "no settled cycle";
    }
    const auto& g = m.gait;
    return "| " + label + " | " + num(m.skating.foot[0]) + " / " + num(m.skating.foot[1]) + " / **" + num(m.skating.overall) +
           "** | " + num(g.foot[0].stances_per_cycle) + " / " + num(g.foot[1].stances_per_cycle) + " (" +
           std::to_string(g.cycles) + ") | " + num(g.foot[0].duty) + " / " + num(g.foot[1].duty) + " | " +
           num(g.standstill_time, 1) + " | " + num(m.posture.tilt_p99_deg, 1) + " / " + num(m.posture.tilt_max_deg, 1) +
           " | " + num(m.posture.reach_max) + " | " + std::to_string(m.pops.frames) + " | " + tracking + " | " + met + " |\n";
}

const char* const k_md_header =
    "| motion | skating cm/s (L / R / **both**) | stances per cycle L / R (cycles) | duty L / R | standstill s | "
    "tilt p99 / max deg | reach max | pops | tracking (v / omega / v_l) | met |\n"
    "|---|---|---|---|---|---|---|---|---|---|\n";

std::string baseline_rows(const off::raw_baseline& b, const off::quality_targets& q) {
    if (b.clips == 0) return "| **raw clips** | none given | | | | | | | | |\n";
    std::string s = "| **raw clips (" + std::to_string(b.clips) + ")** | median **" + num(b.skating_median) + "** (" +
                    num(b.skating_min) + "-" + num(b.skating_max) + ") | " + num(b.stances_per_cycle_min) + "-" +
                    num(b.stances_per_cycle_max) + " (" + std::to_string(b.cycles) + ") | " + num(b.duty_min) + "-" +
                    num(b.duty_max) + " | | p99 up to " + num(b.tilt_p99_max_deg, 1) + " / max **" + num(b.tilt_max_deg, 1) +
                    "** | **" + num(b.reach_max) + "** | " + std::to_string(b.pop_frames) + " | | |\n";
    s += "| **target** | " + off::target_text(off::quality_rule::skating, b, q) + " | " +
         off::target_text(off::quality_rule::stances, b, q) + " | " + off::target_text(off::quality_rule::duty, b, q) +
         " | | " + off::target_text(off::quality_rule::tilt, b, q) + " | " + off::target_text(off::quality_rule::reach, b, q) +
         " | " + off::target_text(off::quality_rule::pops, b, q) + " | " + off::target_text(off::quality_rule::tracking, b, q) +
         " | |\n";
    return s;
}

std::vector<std::string> split(const std::string& s) {
    std::vector<std::string> out;
    std::stringstream ss(s);
    std::string item;
    while (std::getline(ss, item, ','))
        if (!item.empty()) out.push_back(item);
    return out;
}

bool is_bvh(const std::string& f) {
    if (f.size() < 4) return false;
    std::string e = f.substr(f.size() - 4);
    std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return e == ".bvh";
}

struct run_setup {
    std::vector<loco::motion_clip> clips;
    std::vector<std::string> names;
    bool json = false;
    std::string table;
    std::string svg_dir;  // --svg DIR: one SVG per script
    bool per_clip = false, loo = false, check = false, foot_lock = true;
    double fps = 60;
    std::vector<std::string> scripts;  // empty: all
};

// Measures the raw clips; prints their rows. Returns false on an error (printed).
bool measure_raw(const run_setup& s, std::vector<measured>& out) {
    for (std::size_t i = 0; i < s.clips.size(); ++i) {
        auto m = off::measure_motion(s.clips[i], s.names[i]);
        if (!m) {
            std::fprintf(stderr, "loco quality: %s\n", m.err().to_string().c_str());
            return false;
        }
        measured x;
        x.m = std::move(*m);
        out.push_back(std::move(x));
    }
    return true;
}

void emit(const run_setup& s, const std::string& md, const std::vector<std::string>& json_lines, int& status) {
    if (s.json || !s.table.empty())
        for (const auto& l : json_lines) std::printf("%s\n", l.c_str());
    if (!s.table.empty()) {
        if (std::FILE* f = std::fopen(s.table.c_str(), "wb")) {
            std::fwrite(md.data(), 1, md.size(), f);
            std::fclose(f);
        } else {
            std::fprintf(stderr, "loco quality: cannot write %s\n", s.table.c_str());
            status = loco_cli::exit_failure;
        }
    } else if (!s.json) {
        std::fwrite(md.data(), 1, md.size(), stdout);
    }
}

template <class Scalar>
int run_measures(const loco::motion_library<Scalar>* lib, const run_setup& s) {
    const off::quality_targets targets;
    std::vector<measured> raw;
    if (!measure_raw(s, raw)) return loco_cli::exit_usage;
    std::vector<off::motion_measures> raw_m;
    for (const auto& r : raw) raw_m.push_back(r.m);
    const off::raw_baseline base = off::baseline_of(raw_m);
    std::vector<std::string> json;
    {
        loco_cli::json_object o;
        o.add("measure", "baseline").add("clips", static_cast<unsigned long>(base.clips)).add("skating_median_cm_s", base.skating_median)
            .add("skating_min_cm_s", base.skating_min).add("skating_max_cm_s", base.skating_max).add("tilt_max_deg", base.tilt_max_deg)
            .add("tilt_p99_max_deg", base.tilt_p99_max_deg).add("reach_max", base.reach_max).add("duty_min", base.duty_min)
            .add("duty_max", base.duty_max).add("stances_per_cycle_min", base.stances_per_cycle_min)
            .add("stances_per_cycle_max", base.stances_per_cycle_max).add("cycles", static_cast<unsigned long>(base.cycles))
            .add("pop_frames", static_cast<unsigned long>(base.pop_frames));
        json.push_back(o.str());
        loco_cli::json_object t;
        t.add("measure", "targets");
        for (std::size_t r = 0; r < off::quality_rule_count; ++r)
            t.add(off::to_string(static_cast<off::quality_rule>(r)), off::target_text(static_cast<off::quality_rule>(r), base, targets));
        json.push_back(t.str());
    }
    for (const auto& r : raw) json.push_back(motion_json(r, "raw", nullptr).str());

    std::string md = "## Raw clips and loco's output\n\n";
    md += k_md_header;
    md += baseline_rows(base, targets);
    if (s.per_clip)
        for (const auto& r : raw) md += md_row("raw: " + r.m.name, r.m, {});
    bool all_pass = true;
    int status = loco_cli::exit_ok;
    if (lib) {
        auto space = loco::control_space<Scalar>::build(*lib, loco::control_space_options_for(*lib));
        if (!space) {
            std::fprintf(stderr, "loco quality: %s\n", space.err().to_string().c_str());
            return loco_cli::exit_failure;
        }
        loco::controller_options<Scalar> co;
        co.foot_lock.enabled = s.foot_lock;
        auto ctrl = loco::foot_locked_controller<Scalar>::create(*lib, *space, co);
        if (!ctrl) {
            std::fprintf(stderr, "loco quality: foot lock: %s (--foot-lock off runs without it)\n", ctrl.err().to_string().c_str());
            return loco_cli::exit_failure;
        }
        bool backward = false;
        for (std::size_t i = 0; i < lib->sample_count(); ++i) backward = backward || lib->sample(i).backward;
        const auto all = off::standard_scripts();
        std::vector<const off::command_script*> chosen;
        if (s.scripts.empty()) {
            for (const auto& sc : all)
                if (!sc.backward || backward) chosen.push_back(&sc);
        } else {
            for (const auto& n : s.scripts) {
                const auto* sc = off::find_script(all, n);
                if (!sc) return loco_cli::usage_error("quality", "unknown script '" + n + "'");
                if (sc->backward && !backward)
                    return loco_cli::usage_error("quality", "script '" + n + "' needs a library with backward samples");
                chosen.push_back(sc);
            }
        }
        const char* lock = s.foot_lock ? "on" : "off";
        for (const auto* sc : chosen) {
            auto recs = off::run_script(*ctrl, *sc, s.fps);
            if (!recs) {
                std::fprintf(stderr, "loco quality: script %s: %s\n", sc->name.c_str(), recs.err().to_string().c_str());
                return loco_cli::exit_failure;
            }
            if (!s.svg_dir.empty()) {
                loco::motion_svg_options so;
                so.title = "loco quality: " + sc->name + " (foot lock " + lock + ")";
                if (sc->scenario) so.walls = loco::planning::corridor_scenario().walls;
                std::vector<const loco::motion_recording<Scalar>*> drawn;
                for (const auto& rec : *recs) drawn.push_back(&rec);
                const std::string path = s.svg_dir + "/" + sc->name + ".svg";
                if (auto w = loco::write_motion_svg(path, drawn, *lib, so); !w) {
                    std::fprintf(stderr, "loco quality: %s\n", w.err().to_string().c_str());
                    return loco_cli::exit_failure;
                }
            }
            for (const auto& rec : *recs) {
                const std::string agent = sc->scenario ? rec.name : std::string();
                const std::string name = sc->name + (agent.empty() ? "" : " " + agent);
                const loco::motion_clip motion = off::quality_motion(rec, lib->skeleton().hierarchy);
                // Frame k of a recording is the pose after the step from k dt to (k + 1) dt, on the script's clock.
                auto m = off::measure_motion(motion, name, sc->scenario ? nullptr : &sc->commands, rec.frame_time);
                if (!m) {
                    std::fprintf(stderr, "loco quality: script %s: %s\n", name.c_str(), m.err().to_string().c_str());
                    return loco_cli::exit_failure;
                }
                measured x;
                x.m = std::move(*m);
                x.script = sc->name;
                x.agent = agent;
                off::mark_hull(x.m, *space);
                x.rules = off::grade_motion(x.m, base, targets);
                all_pass = all_pass && off::passes(x.rules);
                json.push_back(motion_json(x, "output", lock).str());
                md += md_row(name + " (lock " + lock + ")", x.m, x.rules);
            }
        }
        if (s.loo) {
            auto loo = off::leave_one_out(*lib, space->options());
            if (!loo) {
                std::fprintf(stderr, "loco quality: %s\n", loo.err().to_string().c_str());
                return loco_cli::exit_failure;
            }
            std::vector<std::string> outside;
            for (const auto& x : loo->samples)
                if (!x.inside) outside.push_back(x.name);
            loco_cli::json_object o;
            o.add("measure", "leave_one_out").add("samples", static_cast<unsigned long>(loo->samples.size()))
                .add("inside", static_cast<unsigned long>(loo->inside)).add("phases", loo->phases)
                .add("error_cm", loo->mean_error_cm).add("baseline_cm", loo->mean_baseline_cm).add("improvement", loo->improvement)
                .add("shifted_error_cm", loo->mean_shifted_error_cm).add("weight_square", loo->mean_weight_square)
                .add("outside", outside);
            json.push_back(o.str());
            for (const auto& x : loo->samples) {
                loco_cli::json_object p;
                p.add("measure", "leave_one_out_sample").add("name", x.name).add("clip", x.clip)
                    .add("left_out", static_cast<unsigned long>(x.left_out)).add("inside", x.inside).add("nearest", x.nearest)
                    .add("baseline_cm", x.baseline_cm);
                if (x.inside) {
                    p.add("error_cm", x.error_cm).add("shifted_error_cm", x.shifted_error_cm).add("best_shift", x.best_shift)
                        .add("weight_square", x.weight_square);
                    std::vector<std::string> names;
                    std::vector<double> weights;
                    for (const auto& bw : x.blend) {
                        names.push_back(bw.first);
                        weights.push_back(bw.second);
                    }
                    p.add("blend", names).add("weights", weights);
                }
                if (!x.error.empty()) p.add("error", x.error);
                json.push_back(p.str());
            }
            md += "\n## Leave-one-out fidelity\n\n| samples | inside the others' hull | blend error cm | nearest sample cm | "
                  "improvement |\n|---|---|---|---|---|\n| " +
                  std::to_string(loo->samples.size()) + " | " + std::to_string(loo->inside) + " | " + num(loo->mean_error_cm, 3) +
                  " | " + num(loo->mean_baseline_cm, 3) + " | " + num(loo->improvement * 100, 1) + " % |\n";
        }
        if (lib->data().description.find("SYNTHETIC") != std::string::npos)
            md += "\nThe library is the SYNTHETIC walker's (procedural motion, not motion capture).\n";
    }
    emit(s, md, json, status);
    if (status != loco_cli::exit_ok) return status;
    return s.check && !all_pass ? loco_cli::exit_failure : loco_cli::exit_ok;
}

int run_quality(int argc, char** argv) {
    auto a = loco_cli::parse_args(argc, argv, {"--table", "--fps", "--scripts", "--foot-lock", "--svg"},
                                  {"--synthetic", "--per-clip", "--loo", "--json", "--check"});
    if (!a.error.empty()) return loco_cli::usage_error("quality", a.error);
    run_setup s;
    s.fps = a.get_number("--fps", 60);
    if (!a.error.empty()) return loco_cli::usage_error("quality", a.error);
    if (!(s.fps >= 10 && s.fps <= 1000)) return loco_cli::usage_error("quality", "--fps must be in [10, 1000]");
    const std::string lock = a.get("--foot-lock", "on");
    if (lock != "on" && lock != "off") return loco_cli::usage_error("quality", "--foot-lock takes on or off, got '" + lock + "'");
    s.foot_lock = lock == "on";
    s.json = a.has("--json");
    s.table = a.get("--table");
    s.svg_dir = a.get("--svg");
    if (struct stat st {}; !s.svg_dir.empty() && !(::stat(s.svg_dir.c_str(), &st) == 0 && S_ISDIR(st.st_mode)))
        return loco_cli::usage_error("quality", "--svg needs an existing folder, got '" + s.svg_dir + "'");
    s.per_clip = a.has("--per-clip");
    s.loo = a.has("--loo");
    s.check = a.has("--check");
    const std::string scripts = a.get("--scripts", "all");
    if (scripts != "all") s.scripts = split(scripts);
    const bool synthetic = a.has("--synthetic");
    std::string lib_path;
    for (const auto& p : a.positional) {
        if (is_bvh(p)) continue;
        if (synthetic || !lib_path.empty())
            return loco_cli::usage_error("quality", "expected one LIB (or --synthetic) and BVH clips, got '" + p + "'");
        lib_path = p;
    }
    if (!synthetic && lib_path.empty() && a.positional.empty())
        return loco_cli::usage_error("quality", "expected LIB, --synthetic or BVH clips");
    for (const auto& f : a.positional) {
        if (!is_bvh(f)) continue;
        loco::bvh_read_options ro;
        ro.leading_tpose = loco::bvh_tpose::detect;
        auto c = loco::read_bvh_file(f, ro);
        if (!c) {
            std::fprintf(stderr, "loco quality: %s\n", c.err().to_string().c_str());
            return loco_cli::exit_usage;
        }
        s.clips.push_back(std::move(*c));
        s.names.push_back(f);
    }
    if (synthetic) {
        if (s.clips.empty())
            for (const auto& sp : off::default_synthetic_set()) {
                auto c = off::synthesize_walk(sp.command, sp.name);
                if (!c || c->standing) continue;
                s.clips.push_back(std::move(c->clip));
                s.names.push_back(sp.name);
            }
        auto lib = loco_cli::builtin_library();
        if (!lib) {
            std::fprintf(stderr, "loco quality: %s\n", lib.err().to_string().c_str());
            return loco_cli::exit_failure;
        }
        return run_measures<double>(&*lib, s);
    }
    if (lib_path.empty()) return run_measures<double>(nullptr, s);
    auto info = loco::peek_library(lib_path);
    if (!info) {
        std::fprintf(stderr, "loco quality: %s\n", info.err().to_string().c_str());
        return loco_cli::exit_usage;
    }
    if (info->scalar_size == 4) {
        auto lib = loco::load_library<float>(lib_path);
        if (!lib) {
            std::fprintf(stderr, "loco quality: %s\n", lib.err().to_string().c_str());
            return loco_cli::exit_usage;
        }
        return run_measures<float>(&*lib, s);
    }
    auto lib = loco::load_library<double>(lib_path);
    if (!lib) {
        std::fprintf(stderr, "loco quality: %s\n", lib.err().to_string().c_str());
        return loco_cli::exit_usage;
    }
    return run_measures<double>(&*lib, s);
}

}  // namespace

LOCO_CLI_COMMAND("quality",
                 "quality [LIB | --synthetic] [CLIPS.bvh...] [--scripts LIST] [--fps F] [--foot-lock on|off] [--per-clip] "
                 "[--loo] [--table OUT.md] [--svg DIR] [--json] [--check]",
                 k_quality_help, run_quality);
