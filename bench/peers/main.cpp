// loco against CGAL on identical inputs, in one process built with one set of flags (bench/peers/CMakeLists.txt
// builds this program twice: -O2 for generic x86-64 and -O3 -march=native).
//
// Inputs, from one generator (streams.hpp) and shared by both peers: the library-shaped control space (68 points,
// bench/bench_point_sets.hpp), 1e3, 1e5 and 1e6 points uniform in the unit cube, the 10x10x10 integer grid. Query
// streams of 4096 points, all inside the convex hull (each kept only when both peers locate it inside):
//   drift   a joystick-like low-pass random walk, mean step 0.5 % of the bounding-box diagonal, reflected at the hull;
//   random  uniform in the bounding box, rejected outside the hull.
// Cases: build (every set); locate with weights, hinted by the previous query's cell, on drift and on random;
// cold locate (no hint: each peer's own default start) on random. Each case runs loco, CGAL, loco, CGAL, ...
// (--reps rounds, default 7; each round at least --min-ms of work) and reports medians of the CPU time of the
// benchmark's thread (peer.hpp thread_seconds: robust to other processes on the machine); the ratio is
// CGAL time / loco time (> 1: loco faster). Before timing, every query's cell and weights are cross-checked: both
// peers must find it inside, with weights that sum to 1 and reconstruct the query, and on sets in general position
// (random) the same cell.
//
// Targets (printed as met or MISSED, never an exit status: timings are noisy): hinted drift >= x2 and cold >= x1 at
// 68, 1e3 and 1e5 points; build >= x1 at every size.
// Usage: loco_peers_<variant> [--reps N] [--min-ms T] [--json FILE] [--skip-1e6]
#include "peer.hpp"
#include "streams.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#ifndef LOCO_PEERS_VARIANT
#define LOCO_PEERS_VARIANT "unknown"
#endif
#ifndef LOCO_PEERS_FLAGS
#define LOCO_PEERS_FLAGS "unknown"
#endif

namespace {

using loco_peers::peer;
using loco_peers::point3;

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct row {
    std::string kind, set, stream, target;  // target: "" (none), "x2", "x1"
    std::size_t points = 0;
    std::vector<double> loco, cgal;         // per round: ns per query (locate) or seconds per build
    double ratio() const { return median(cgal) / median(loco); }
    double goal() const { return target == "x2" ? 2.0 : target == "x1" ? 1.0 : 0.0; }
};

struct options {
    int reps = 7;
    double min_ms = 30;
    std::string json;
    bool skip_1e6 = false;
};

// Cross-check of one query stream; returns an empty string or the first disagreement.
std::string cross_check(const peer& a, const peer& b, const std::vector<point3>& pts, const std::vector<point3>& qs,
                        bool same_cells) {
    std::size_t differing = 0;
    for (const point3& q : qs) {
        const loco_peers::located la = a.locate_one(q), lb = b.locate_one(q);
        for (const auto* l : {&la, &lb}) {
            if (!l->inside) return "a query inside the hull was located outside";
            double sum = 0, rec[3] = {0, 0, 0};
            for (std::size_t i = 0; i < 4; ++i) {
                if (!(l->weights[i] > -1e-9 && l->weights[i] < 1 + 1e-9)) return "a weight outside [0, 1]";
                sum += l->weights[i];
                for (std::size_t k = 0; k < 3; ++k) rec[k] += l->weights[i] * pts[static_cast<std::size_t>(l->vertices[i])][k];
            }
            if (std::fabs(sum - 1) > 1e-9) return "weights that do not sum to 1";
            for (std::size_t k = 0; k < 3; ++k)
                if (std::fabs(rec[k] - q[k]) > 1e-9 * (1 + std::fabs(q[k]))) return "weights that do not reconstruct the query";
        }
        if (la.vertices != lb.vertices) ++differing;
    }
    if (same_cells && differing) return std::to_string(differing) + " queries located in different cells";
    return {};
}

// Rounds so that a locate round lasts about min_ms: one untimed-for-the-result calibration pass.
int passes_for(const peer& p, const std::vector<point3>& qs, bool hinted, double min_ms, double& sink) {
    const double ns = p.locate(qs, hinted, 1, sink);
    const double per_pass_ms = ns * static_cast<double>(qs.size()) * 1e-6;
    return std::max(1, static_cast<int>(std::ceil(min_ms / std::max(per_pass_ms, 1e-3))));
}

void time_locate(row& r, const peer& lo, const peer& cg, const std::vector<point3>& qs, bool hinted, const options& o,
                 double& sink) {
    const int pl = passes_for(lo, qs, hinted, o.min_ms, sink), pc = passes_for(cg, qs, hinted, o.min_ms, sink);
    for (int i = 0; i < o.reps; ++i) {
        r.loco.push_back(lo.locate(qs, hinted, pl, sink));
        r.cgal.push_back(cg.locate(qs, hinted, pc, sink));
    }
}

void time_build(row& r, peer& lo, peer& cg, const std::vector<point3>& pts, const options& o) {
    const double first = lo.build(pts, 1);
    cg.build(pts, 1);
    const int times = std::max(1, static_cast<int>(o.min_ms * 1e-3 / std::max(first, 1e-7)));
    const int reps = pts.size() >= 1000000 ? std::min(o.reps, 3) : o.reps;
    for (int i = 0; i < reps; ++i) {
        r.loco.push_back(lo.build(pts, times));
        r.cgal.push_back(cg.build(pts, times));
    }
}

std::string fmt_time(const row& r, double v) {
    char b[64];
    if (r.kind == "build") {
        if (v >= 1) std::snprintf(b, sizeof b, "%.3f s", v);
        else if (v >= 1e-3) std::snprintf(b, sizeof b, "%.3f ms", v * 1e3);
        else std::snprintf(b, sizeof b, "%.1f us", v * 1e6);
    } else {
        std::snprintf(b, sizeof b, "%.1f ns", v);
    }
    return b;
}

std::string json_array(const std::vector<double>& v) {
    std::ostringstream s;
    s.precision(6);
    s << '[';
    for (std::size_t i = 0; i < v.size(); ++i) s << (i ? "," : "") << v[i];
    s << ']';
    return s.str();
}

std::string json_escape(const std::string& in) {
    std::string out;
    for (char c : in) {
        if (c == '"' || c == '\\') out += '\\';
        if (static_cast<unsigned char>(c) >= 0x20) out += c;
    }
    return out;
}

}  // namespace

int main(int argc, char** argv) {
    options o;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--reps" && i + 1 < argc) o.reps = std::max(1, std::atoi(argv[++i]));
        else if (a == "--min-ms" && i + 1 < argc) o.min_ms = std::max(0.0, std::atof(argv[++i]));
        else if (a == "--json" && i + 1 < argc) o.json = argv[++i];
        else if (a == "--skip-1e6") o.skip_1e6 = true;
        else return std::fprintf(stderr, "usage: %s [--reps N] [--min-ms T] [--json FILE] [--skip-1e6]\n", argv[0]), 2;
    }
    auto lo = loco_peers::make_loco_peer();
    auto cg = loco_peers::make_cgal_peer();
    std::printf("loco against %s, variant %s, flags: %s\ncompiler: %s\n", cg->name().c_str(), LOCO_PEERS_VARIANT,
                LOCO_PEERS_FLAGS, __VERSION__);
    std::fflush(stdout);

    struct set_def {
        std::string name;
        std::vector<point3> pts;
        bool locate, general_position, targeted;  // targeted: the targets apply to this set
    };
    std::vector<set_def> sets;
    sets.push_back({"library68", loco_peers::library_shaped(), true, false, true});
    sets.push_back({"uniform1e3", loco_peers::random_cube(1000, 12345), true, true, true});
    sets.push_back({"uniform1e5", loco_peers::random_cube(100000, 12345), true, true, true});
    if (!o.skip_1e6) sets.push_back({"uniform1e6", loco_peers::random_cube(1000000, 12345), false, true, true});
    sets.push_back({"grid10", loco_peers::grid10(), true, false, false});

    std::vector<row> rows;
    double sink = 0;
    for (const auto& s : sets) {
        const bool targeted = s.targeted;
        row b{"build", s.name, "-", targeted ? "x1" : "", s.pts.size(), {}, {}};
        time_build(b, *lo, *cg, s.pts, o);
        if (lo->cell_count() != cg->cell_count() && s.general_position) {
            std::fprintf(stderr, "%s: loco has %zu cells, CGAL %zu\n", s.name.c_str(), lo->cell_count(), cg->cell_count());
            return 1;
        }
        rows.push_back(b);
        if (!s.locate) continue;
        auto inside = [&](const point3& q) { return lo->locate_one(q).inside && cg->locate_one(q).inside; };
        const auto drift = loco_peers::drift_stream(s.pts, inside, 1);
        const auto random = loco_peers::random_stream(s.pts, inside, 3);
        for (const auto* qs : {&drift, &random}) {
            const std::string err = cross_check(*lo, *cg, s.pts, *qs, s.general_position);
            if (!err.empty()) {
                std::fprintf(stderr, "%s, %s queries: %s\n", s.name.c_str(), qs == &drift ? "drift" : "random", err.c_str());
                return 1;
            }
        }
        row hd{"locate_hinted", s.name, "drift", targeted ? "x2" : "", s.pts.size(), {}, {}};
        time_locate(hd, *lo, *cg, drift, true, o, sink);
        row hr{"locate_hinted", s.name, "random", "", s.pts.size(), {}, {}};
        time_locate(hr, *lo, *cg, random, true, o, sink);
        row cr{"locate_cold", s.name, "random", targeted ? "x1" : "", s.pts.size(), {}, {}};
        time_locate(cr, *lo, *cg, random, false, o, sink);
        rows.push_back(hd);
        rows.push_back(hr);
        rows.push_back(cr);
    }

    std::printf("\n%-14s %-11s %-7s %12s %12s %8s  %s\n", "case", "set", "queries", "loco", "CGAL", "CGAL/loco", "target");
    int missed = 0;
    for (const row& r : rows) {
        std::string verdict = "-";
        if (!r.target.empty()) {
            const bool met = r.ratio() >= r.goal();
            missed += met ? 0 : 1;
            verdict = ">= " + r.target + (met ? ": met" : ": MISSED");
        }
        std::printf("%-14s %-11s %-7s %12s %12s %8.2f  %s\n", r.kind.c_str(), r.set.c_str(), r.stream.c_str(),
                    fmt_time(r, median(r.loco)).c_str(), fmt_time(r, median(r.cgal)).c_str(), r.ratio(), verdict.c_str());
    }
    std::printf("%d target%s missed (medians of %d alternating rounds; locate: ns per query with weights, build: time "
                "per triangulation)\n",
                missed, missed == 1 ? "" : "s", o.reps);
    if (sink == 12345.678) std::printf(" ");  // keeps the sink alive

    if (!o.json.empty()) {
        std::ofstream f(o.json);
        f << "{\"benchmark\":\"peers\",\"variant\":\"" << LOCO_PEERS_VARIANT << "\",\"flags\":\"" << json_escape(LOCO_PEERS_FLAGS)
          << "\",\"compiler\":\"" << json_escape(__VERSION__) << "\",\"peer\":\"" << json_escape(cg->name())
          << "\",\"reps\":" << o.reps << ",\"rows\":[";
        for (std::size_t i = 0; i < rows.size(); ++i) {
            const row& r = rows[i];
            f << (i ? "," : "") << "{\"kind\":\"" << r.kind << "\",\"set\":\"" << r.set << "\",\"points\":" << r.points
              << ",\"queries\":\"" << r.stream << "\",\"unit\":\"" << (r.kind == "build" ? "s" : "ns") << "\",\"target\":\""
              << r.target << "\",\"loco\":" << json_array(r.loco) << ",\"cgal\":" << json_array(r.cgal) << "}";
        }
        f << "]}\n";
        if (!f) return std::fprintf(stderr, "cannot write %s\n", o.json.c_str()), 1;
    }
    return 0;
}
