// loco quality: the motion-quality measures of offline/quality.hpp (leave-one-out fidelity vs a nearest-sample
// baseline, stance foot slide with the foot lock off and on, per-cycle velocity tracking), one JSON object per line,
// and a Markdown table.
#include "builtin_library.hpp"
#include "cli.hpp"

#include <loco/io/bvh.hpp>
#include <loco/io/library_io.hpp>
#include <loco/offline/quality.hpp>
#include <loco/offline/synthetic_walker.hpp>
#include <loco/runtime/control_space.hpp>
#include <loco/runtime/controller.hpp>
#include <loco/runtime/foot_lock.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace {

namespace off = loco::offline;

const char* const k_quality_help =
    "measure the motion quality of a library; one JSON object per line, and a Markdown table\n"
    "  LIB              a library file (loco build -o LIB ...); or --synthetic for the built-in SYNTHETIC library\n"
    "  CLIPS...         BVH clips whose own foot slide is the baseline row (with --synthetic and no CLIPS: the\n"
    "                   synthetic walker's 68 clips)\n"
    "  --synthetic      use the built-in synthetic walker library (procedural motion, not motion capture)\n"
    "  --table OUT.md   write the Markdown table there (default quality.md)\n"
    "  --fps F          controller steps per second of the synthesised motion (default 60)\n"
    "  --only M         run only measure M: slide, loo or tracking (default: all three)\n"
    "  --per-sample     also print one leave_one_out_sample object per library sample\n"
    "  --check          exit 1 when a target is missed\n"
    "measures (see offline/quality.hpp for the exact definitions):\n"
    "  foot_slide       per command script (straight 0.6/1.0/1.4 m/s, curves left/right, side steps left/right, a\n"
    "                   mixed script, the corridor scenario's agents A and B), foot_lock off and on: the horizontal\n"
    "                   distance the foot's support point (lower of heel and ball) travels per stance, cm: stances,\n"
    "                   mean_cm, p95_cm, max_cm; script \"all\" pools the scripts (target with the lock on: mean <= 1,\n"
    "                   p95 <= 2); script \"clips\" is the CLIPS themselves. With the lock on also: releases,\n"
    "                   early_releases (by the correction cap or reach), mean/max_release_cm (correction when the\n"
    "                   lock let go, faded out over 0.15 s), max_correction_cm\n"
    "  leave_one_out    every sample rebuilt from the others at its own velocities vs its own cycle, RMS over the\n"
    "                   joint rotation channels in degrees, against playing the nearest other sample: samples, inside,\n"
    "                   rms_deg, baseline_rms_deg, improvement (target >= 0.25), outside (names)\n"
    "  velocity_tracking constant commands at every sample and between neighbours (filter off), every complete cycle\n"
    "                   after the first measured at the mid-shoulder point: commands, cycles, passed (within 5 % or\n"
    "                   0.03 absolute), worst_v, worst_omega, worst_v_lateral (largest |error|)\n"
    "the foot lock (runtime/foot_lock.hpp) is applied after each controller step with its default options\n";

struct row {
    std::string measure, item, lock, count, mean, p95, max, target, pass;
};

std::string num(double v, int digits = 2) {
    char b[40];
    std::snprintf(b, sizeof b, "%.*f", digits, v);
    return b;
}

loco_cli::json_object slide_json(const std::string& script, const std::string& agent, const char* lock,
                                 const off::slide_summary& s) {
    loco_cli::json_object o;
    o.add("measure", "foot_slide").add("script", script);
    if (!agent.empty()) o.add("agent", agent);
    o.add("foot_lock", lock).add("stances", static_cast<unsigned long>(s.stances)).add("mean_cm", s.mean * 100).add(
        "p95_cm", s.p95 * 100).add("max_cm", s.max * 100);
    return o;
}

template <class Scalar>
loco::result<loco::control_space<Scalar>> space_for(const loco::motion_library<Scalar>& lib) {
    loco::control_space_options<Scalar> o;
    for (std::size_t i = 0; i < lib.sample_count(); ++i)
        if (lib.sample(i).backward) o.parametrization = loco::control_parametrization::signed_forward;
    return loco::control_space<Scalar>::build(lib, o);
}

template <class Scalar>
int run_measures(const loco::motion_library<Scalar>& lib, const std::vector<loco::motion_clip>& clips,
                 const std::vector<std::string>& clip_names, loco_cli::args& a) {
    const double fps = a.get_number("--fps", 60);
    if (!a.error.empty()) return loco_cli::usage_error("quality", a.error);
    if (!(fps >= 10 && fps <= 1000)) return loco_cli::usage_error("quality", "--fps must be in [10, 1000]");
    const std::string only = a.get("--only");
    if (!only.empty() && only != "slide" && only != "loo" && only != "tracking")
        return loco_cli::usage_error("quality", "--only takes slide, loo or tracking");
    const std::string table = a.get("--table", "quality.md");
    auto space = space_for(lib);
    if (!space) {
        std::fprintf(stderr, "loco quality: %s\n", space.err().to_string().c_str());
        return loco_cli::exit_failure;
    }
    std::vector<row> rows;
    bool all_pass = true;

    if (only.empty() || only == "slide") {
        auto fl = loco::foot_lock<Scalar>::create(lib);
        if (!fl) {
            std::fprintf(stderr, "loco quality: %s\n", fl.err().to_string().c_str());
            return loco_cli::exit_failure;
        }
        const loco::controller<Scalar> ctrl(lib, *space);
        std::vector<off::stance_slide> pooled_off, pooled_on;
        std::size_t releases = 0, early = 0;
        double release_sum = 0, max_release = 0;
        for (const auto& s : off::standard_scripts()) {
            auto recs = off::run_script(ctrl, s, fps);
            if (!recs) {
                std::fprintf(stderr, "loco quality: script %s: %s\n", s.name.c_str(), recs.err().to_string().c_str());
                return loco_cli::exit_failure;
            }
            for (auto& rec : *recs) {
                const std::string agent = s.scenario ? rec.name : std::string();
                const auto so = off::all_stance_slides(off::recording_foot_tracks(*fl, rec));
                off::foot_lock_stats st;
                off::apply_foot_lock(*fl, rec, &st);
                const auto sn = off::all_stance_slides(off::recording_foot_tracks(*fl, rec));
                pooled_off.insert(pooled_off.end(), so.begin(), so.end());
                pooled_on.insert(pooled_on.end(), sn.begin(), sn.end());
                const auto mo = off::summarize_slides(so), mn = off::summarize_slides(sn);
                slide_json(s.name, agent, "off", mo).print();
                slide_json(s.name, agent, "on", mn)
                    .add("releases", static_cast<unsigned long>(st.releases))
                    .add("early_releases", static_cast<unsigned long>(st.early_releases))
                    .add("mean_release_cm", st.mean_release * 100)
                    .add("max_release_cm", st.max_release * 100)
                    .add("max_correction_cm", st.max_correction * 100)
                    .print();
                releases += st.releases;
                early += st.early_releases;
                release_sum += st.mean_release * static_cast<double>(st.releases);
                max_release = std::max(max_release, st.max_release);
                const std::string item = s.name + (agent.empty() ? "" : " " + agent);
                rows.push_back({"foot slide (cm/stance)", item, "off", std::to_string(mo.stances), num(mo.mean * 100),
                                num(mo.p95 * 100), num(mo.max * 100), "", ""});
                rows.push_back({"foot slide (cm/stance)", item, "on", std::to_string(mn.stances), num(mn.mean * 100),
                                num(mn.p95 * 100), num(mn.max * 100), "", ""});
            }
        }
        const auto po = off::summarize_slides(pooled_off), pn = off::summarize_slides(pooled_on);
        const bool pass = pn.stances > 0 && pn.mean <= 0.01 && pn.p95 <= 0.02;
        all_pass = all_pass && pass;
        slide_json("all", "", "off", po).print();
        slide_json("all", "", "on", pn)
            .add("releases", static_cast<unsigned long>(releases))
            .add("early_releases", static_cast<unsigned long>(early))
            .add("mean_release_cm", releases ? release_sum / static_cast<double>(releases) * 100 : 0.0)
            .add("max_release_cm", max_release * 100)
            .add("target_mean_cm", 1.0)
            .add("target_p95_cm", 2.0)
            .add("pass", pass)
            .print();
        rows.push_back({"foot slide (cm/stance)", "**all scripts**", "off", std::to_string(po.stances), num(po.mean * 100),
                        num(po.p95 * 100), num(po.max * 100), "", ""});
        rows.push_back({"foot slide (cm/stance)", "**all scripts**", "on", std::to_string(pn.stances), num(pn.mean * 100),
                        num(pn.p95 * 100), num(pn.max * 100), "mean <= 1, p95 <= 2", pass ? "yes" : "NO"});
        if (!clips.empty()) {
            std::vector<off::stance_slide> cs;
            std::size_t used = 0;
            for (std::size_t i = 0; i < clips.size(); ++i) {
                auto t = off::clip_foot_tracks(clips[i], clip_names[i]);
                if (!t) {
                    loco_cli::json_object e;
                    e.add("measure", "foot_slide").add("script", "clips").add("file", clip_names[i]).add("error",
                                                                                                         t.err().to_string());
                    e.print();
                    continue;
                }
                const auto s = off::all_stance_slides(*t);
                cs.insert(cs.end(), s.begin(), s.end());
                ++used;
            }
            const auto m = off::summarize_slides(cs);
            slide_json("clips", "", "none", m).add("clips", static_cast<unsigned long>(used)).print();
            rows.push_back({"foot slide (cm/stance)", "the clips themselves (" + std::to_string(used) + ")", "-",
                            std::to_string(m.stances), num(m.mean * 100), num(m.p95 * 100), num(m.max * 100), "", ""});
        }
    }

    if (only.empty() || only == "loo") {
        auto loo = off::leave_one_out(lib, space->options());
        if (!loo) {
            std::fprintf(stderr, "loco quality: %s\n", loo.err().to_string().c_str());
            return loco_cli::exit_failure;
        }
        std::vector<std::string> outside;
        for (const auto& s : loo->samples) {
            if (!s.inside) outside.push_back(s.name);
            if (a.has("--per-sample")) {
                loco_cli::json_object o;
                o.add("measure", "leave_one_out_sample").add("sample", s.name).add("inside", s.inside);
                if (s.inside) o.add("rms_deg", s.rms_deg);
                o.add("baseline_rms_deg", s.baseline_rms_deg).add("nearest", s.nearest);
                if (!s.error.empty()) o.add("error", s.error);
                o.print();
            }
        }
        const bool pass = loo->inside > 0 && loo->improvement >= 0.25;
        all_pass = all_pass && pass;
        loco_cli::json_object o;
        o.add("measure", "leave_one_out").add("samples", static_cast<unsigned long>(loo->samples.size()))
            .add("inside", static_cast<unsigned long>(loo->inside)).add("rms_deg", loo->mean_rms_deg)
            .add("baseline_rms_deg", loo->mean_baseline_rms_deg).add("improvement", loo->improvement).add("target", 0.25)
            .add("pass", pass).add("outside", outside);
        o.print();
        rows.push_back({"leave-one-out RMS (deg)", std::to_string(loo->inside) + " of " + std::to_string(loo->samples.size()) +
                                                       " samples inside the others' hull",
                        "-", std::to_string(loo->inside), num(loo->mean_rms_deg, 3), "", "", "", ""});
        rows.push_back({"leave-one-out RMS (deg)", "nearest-sample baseline", "-", std::to_string(loo->inside),
                        num(loo->mean_baseline_rms_deg, 3), "", "", "", ""});
        rows.push_back({"leave-one-out RMS (deg)", "improvement over the baseline", "-", "", num(loo->improvement * 100, 1) + " %",
                        "", "", ">= 25 %", pass ? "yes" : "NO"});
    }

    if (only.empty() || only == "tracking") {
        loco::controller_options<Scalar> co;
        co.filter.enabled = false;
        const loco::controller<Scalar> plain(lib, *space, co);
        const auto cmds = off::tracking_commands(lib, *space);
        std::size_t cycles = 0, passed = 0;
        std::array<double, 3> worst{{0, 0, 0}};
        for (const auto& c : cmds) {
            const double period = 1.2;  // s, longer than any walking cycle of the libraries at hand: 4 + cycles
            auto rec = off::run_constant(plain, c, 5 * period, fps);
            if (!rec) {
                std::fprintf(stderr, "loco quality: %s\n", rec.err().to_string().c_str());
                return loco_cli::exit_failure;
            }
            std::array<double, 3> cmd = c;
            if (space->parametrization() == loco::control_parametrization::signed_forward)
                cmd[0] = std::hypot(c[0], c[2]);  // the measure reports the tangential speed
            auto t = off::track_velocities(*rec, lib.skeleton().hierarchy, cmd);
            if (!t) {
                std::fprintf(stderr, "loco quality: %s\n", t.err().to_string().c_str());
                return loco_cli::exit_failure;
            }
            for (const auto& x : *t) {
                ++cycles;
                passed += x.pass ? 1 : 0;
                for (std::size_t k = 0; k < 3; ++k) worst[k] = std::max(worst[k], std::abs(x.error[k]));
            }
        }
        const bool pass = cycles > 0 && passed == cycles;
        all_pass = all_pass && pass;
        loco_cli::json_object o;
        o.add("measure", "velocity_tracking").add("commands", static_cast<unsigned long>(cmds.size()))
            .add("cycles", static_cast<unsigned long>(cycles)).add("passed", static_cast<unsigned long>(passed))
            .add("worst_v", worst[0]).add("worst_omega", worst[1]).add("worst_v_lateral", worst[2]).add("pass", pass);
        o.print();
        rows.push_back({"velocity tracking", std::to_string(cmds.size()) + " commands, cycles within target", "-",
                        std::to_string(cycles), std::to_string(passed) + " / " + std::to_string(cycles), "", "",
                        "5 % or 0.03", pass ? "yes" : "NO"});
        rows.push_back({"velocity tracking", "worst error v / omega / v_l", "-", "",
                        num(worst[0], 3) + " / " + num(worst[1], 3) + " / " + num(worst[2], 3), "", "", "", ""});
    }

    std::string md = "| measure | case | foot lock | n | mean | p95 | max | target | met |\n|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& r : rows)
        md += "| " + r.measure + " | " + r.item + " | " + r.lock + " | " + r.count + " | " + r.mean + " | " + r.p95 + " | " +
              r.max + " | " + r.target + " | " + r.pass + " |\n";
    if (std::FILE* f = std::fopen(table.c_str(), "wb")) {
        std::fwrite(md.data(), 1, md.size(), f);
        std::fclose(f);
    } else {
        std::fprintf(stderr, "loco quality: cannot write %s\n", table.c_str());
        return loco_cli::exit_failure;
    }
    std::fprintf(stderr, "loco quality: table written to %s%s\n", table.c_str(),
                 lib.data().description.find("SYNTHETIC") != std::string::npos ? " (SYNTHETIC library)" : "");
    return a.has("--check") && !all_pass ? loco_cli::exit_failure : loco_cli::exit_ok;
}

int run_quality(int argc, char** argv) {
    auto a = loco_cli::parse_args(argc, argv, {"--table", "--fps", "--only"}, {"--synthetic", "--per-sample", "--check"});
    if (!a.error.empty()) return loco_cli::usage_error("quality", a.error);
    const bool synthetic = a.has("--synthetic");
    if (!synthetic && a.positional.empty()) return loco_cli::usage_error("quality", "expected LIB (or --synthetic)");
    std::vector<std::string> clip_files(a.positional.begin() + (synthetic ? 0 : 1), a.positional.end());
    std::vector<loco::motion_clip> clips;
    std::vector<std::string> names;
    for (const auto& f : clip_files) {
        loco::bvh_read_options ro;
        ro.leading_tpose = loco::bvh_tpose::detect;
        auto c = loco::read_bvh_file(f, ro);
        if (!c) {
            std::fprintf(stderr, "loco quality: %s\n", c.err().to_string().c_str());
            return loco_cli::exit_usage;
        }
        clips.push_back(std::move(*c));
        names.push_back(f);
    }
    if (synthetic) {
        if (clips.empty())
            for (const auto& s : off::default_synthetic_set()) {
                auto c = off::synthesize_walk(s.command, s.name);
                if (!c || c->standing) continue;  // standing has no stance to slide in
                clips.push_back(std::move(c->clip));
                names.push_back(s.name);
            }
        auto lib = loco_cli::builtin_library();
        if (!lib) {
            std::fprintf(stderr, "loco quality: %s\n", lib.err().to_string().c_str());
            return loco_cli::exit_failure;
        }
        return run_measures<double>(*lib, clips, names, a);
    }
    const std::string path = a.positional.front();
    auto info = loco::peek_library(path);
    if (!info) {
        std::fprintf(stderr, "loco quality: %s\n", info.err().to_string().c_str());
        return loco_cli::exit_usage;
    }
    if (info->scalar_size == 4) {
        auto lib = loco::load_library<float>(path);
        if (!lib) {
            std::fprintf(stderr, "loco quality: %s\n", lib.err().to_string().c_str());
            return loco_cli::exit_usage;
        }
        return run_measures<float>(*lib, clips, names, a);
    }
    auto lib = loco::load_library<double>(path);
    if (!lib) {
        std::fprintf(stderr, "loco quality: %s\n", lib.err().to_string().c_str());
        return loco_cli::exit_usage;
    }
    return run_measures<double>(*lib, clips, names, a);
}

}  // namespace

LOCO_CLI_COMMAND("quality", "quality (LIB | --synthetic) [CLIPS...] [--table OUT.md] [--fps F] [--only M] [--per-sample] [--check]",
                 k_quality_help, run_quality);
