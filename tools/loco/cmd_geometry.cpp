// `loco delaunay`, `loco locate`, `loco bench-locate`: the control-space geometry from the command line.
#include "cli.hpp"

#include <loco/geometry/triangulation.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

namespace {

using point = std::array<double, 3>;
using tri_type = loco::geometry::triangulation<double>;

const char* const k_points_format =
    "point files: one point per line, 1 to 3 whitespace-separated numbers (missing coordinates are 0);\n"
    "'#' starts a comment; blank lines are ignored. A malformed or non-finite number is reported as\n"
    "FILE:LINE:COLUMN: reason, exit status 2.\n";

const char* const k_delaunay_help =
    "Delaunay triangulation of a point file (exact predicates, affine dimension 0..3 detected)\n"
    "\n"
    "output: a header line '# dim D cells N', then N lines, one cell each: its D+1 vertices as 0-based indices\n"
    "of the input points (input line order, comments and blank lines not counted), positively oriented\n"
    "(dimension 3: det[b-a, c-a, d-a] > 0; dimension 2: counter-clockwise in the plane's frame, which is\n"
    "(y,z), (z,x) or (x,y) for a plane where x, y or z is constant; dimension 1: increasing along the line).\n"
    "Dimension 0 (one distinct point): one cell with that point. Exactly equal points are merged into the\n"
    "first one; after the cells, one line '# merged I R' per merged point I with its representative R.\n"
    "\n"
    "  --verify        also check the triangulation (orientation, adjacency, empty circumspheres); a failure\n"
    "                  is printed to stderr with exit status 1\n"
    "\n";

const char* const k_locate_help =
    "locate query points in the Delaunay triangulation of a point file\n"
    "\n"
    "output: one line per query: 'inside' or 'outside', then the D+1 vertex indices of the cell (0-based input\n"
    "point indices), then their D+1 barycentric weights (17 significant digits, each in [0, 1], sum 1).\n"
    "Outside the hull (or off the affine hull of lower-dimensional points) the weights are those of the nearest\n"
    "point of the hull (Euclidean); a vertex of the cell that is off that facet has weight 0. Queries are\n"
    "located in file order, each walk starting from the previous query's cell.\n"
    "\n";

const char* const k_bench_help =
    "time point location plus weights over a whole query file\n"
    "\n"
    "  --hint H        previous (default: each walk starts from the previous query's cell) or none (cold start\n"
    "                  from the triangulation's jump grid)\n"
    "  --repeat N      timed passes over the query file (default 5) after one untimed pass\n"
    "\n"
    "output: one JSON line: points, vertices, dim, cells, queries, hint, repeat, median_ns_per_query,\n"
    "min_ns_per_query (over the passes), inside, clamped (in the untimed pass), mean_steps, build_ms.\n"
    "\n";

bool read_points(const std::string& file, std::vector<point>& out, std::string& err) {
    std::ifstream in(file);
    if (!in) {
        err = file + ": cannot open";
        return false;
    }
    std::string line;
    int lineno = 0;
    while (std::getline(in, line)) {
        ++lineno;
        const auto hash = line.find('#');
        if (hash != std::string::npos) line.resize(hash);
        point p{{0, 0, 0}};
        int count = 0;
        std::size_t i = 0;
        while (i < line.size()) {
            while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
            if (i >= line.size()) break;
            std::size_t j = i;
            while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != '\r') ++j;
            const std::string tok = line.substr(i, j - i);
            const std::string where = file + ":" + std::to_string(lineno) + ":" + std::to_string(i + 1) + ": ";
            if (count == 3) {
                err = where + "more than 3 numbers on a line";
                return false;
            }
            char* end = nullptr;
            const double v = std::strtod(tok.c_str(), &end);
            if (end == tok.c_str() || *end != '\0') {
                err = where + "not a number: '" + tok + "'";
                return false;
            }
            if (!std::isfinite(v)) {
                err = where + "non-finite coordinate '" + tok + "'";
                return false;
            }
            p[static_cast<std::size_t>(count++)] = v;
            i = j;
        }
        if (count > 0) out.push_back(p);
    }
    return true;
}

bool build(const std::string& file, std::vector<point>& pts, loco::result<tri_type>* tri, const char* cmd, int& status) {
    std::string err;
    if (!read_points(file, pts, err)) {
        std::fprintf(stderr, "loco %s: %s\n", cmd, err.c_str());
        status = loco_cli::exit_usage;
        return false;
    }
    if (pts.empty()) {
        std::fprintf(stderr, "loco %s: %s: no points\n", cmd, file.c_str());
        status = loco_cli::exit_usage;
        return false;
    }
    *tri = tri_type::build(loco::span<const point>(pts.data(), pts.size()));
    if (!tri->ok()) {
        std::fprintf(stderr, "loco %s: %s: %s\n", cmd, file.c_str(), tri->err().to_string().c_str());
        status = loco_cli::exit_usage;
        return false;
    }
    return true;
}

int run_delaunay(int argc, char** argv) {
    loco_cli::args a = loco_cli::parse_args(argc, argv, {}, {"--verify"});
    if (!a.error.empty()) return loco_cli::usage_error("delaunay", a.error);
    if (a.positional.size() != 1) return loco_cli::usage_error("delaunay", "needs exactly one POINTS file");
    std::vector<point> pts;
    loco::result<tri_type> tri{loco::make_error(loco::error_code::invalid_argument, "not built")};
    int status = 0;
    if (!build(a.positional[0], pts, &tri, "delaunay", status)) return status;
    const int dim = tri->dimension();
    std::printf("# dim %d cells %zu\n", dim, tri->cell_count());
    for (std::size_t c = 0; c < tri->cell_count(); ++c) {
        const auto v = tri->cell_vertices(c);
        std::string s;
        for (int i = 0; i <= dim; ++i) s += (i ? " " : "") + std::to_string(v[static_cast<std::size_t>(i)]);
        std::printf("%s\n", s.c_str());
    }
    for (const auto& m : tri->merged()) std::printf("# merged %d %d\n", m.first, m.second);
    if (a.has("--verify")) {
        const auto v = tri->verify();
        if (!v.ok()) {
            std::fprintf(stderr, "loco delaunay: verify failed: %s\n", v.err().to_string().c_str());
            return loco_cli::exit_failure;
        }
    }
    return loco_cli::exit_ok;
}

int run_locate(int argc, char** argv) {
    loco_cli::args a = loco_cli::parse_args(argc, argv, {});
    if (!a.error.empty()) return loco_cli::usage_error("locate", a.error);
    if (a.positional.size() != 2) return loco_cli::usage_error("locate", "needs POINTS and QUERIES files");
    std::vector<point> pts, qs;
    loco::result<tri_type> tri{loco::make_error(loco::error_code::invalid_argument, "not built")};
    int status = 0;
    if (!build(a.positional[0], pts, &tri, "locate", status)) return status;
    std::string err;
    if (!read_points(a.positional[1], qs, err)) {
        std::fprintf(stderr, "loco locate: %s\n", err.c_str());
        return loco_cli::exit_usage;
    }
    const int dim = tri->dimension();
    int hint = -1;
    for (const auto& q : qs) {
        const auto loc = tri->locate(q, hint);
        hint = loc.cell;
        std::string s = loc.status == loco::geometry::locate_status::inside ? "inside" : "outside";
        for (int i = 0; i <= dim; ++i) s += " " + std::to_string(loc.vertices[static_cast<std::size_t>(i)]);
        for (int i = 0; i <= dim; ++i) s += " " + loco_cli::fmt17(loc.weights[static_cast<std::size_t>(i)]);
        std::printf("%s\n", s.c_str());
    }
    return loco_cli::exit_ok;
}

int run_bench_locate(int argc, char** argv) {
    loco_cli::args a = loco_cli::parse_args(argc, argv, {"--hint", "--repeat"});
    if (!a.error.empty()) return loco_cli::usage_error("bench-locate", a.error);
    if (a.positional.size() != 2) return loco_cli::usage_error("bench-locate", "needs POINTS and QUERIES files");
    const std::string hint_mode = a.get("--hint", "previous");
    if (hint_mode != "previous" && hint_mode != "none")
        return loco_cli::usage_error("bench-locate", "--hint must be previous or none");
    const double rep_d = a.get_number("--repeat", 5);
    if (!a.error.empty()) return loco_cli::usage_error("bench-locate", a.error);
    if (rep_d < 1 || rep_d > 1e6 || rep_d != std::floor(rep_d))
        return loco_cli::usage_error("bench-locate", "--repeat must be a positive integer");
    const int repeat = static_cast<int>(rep_d);
    std::vector<point> pts, qs;
    loco::result<tri_type> tri{loco::make_error(loco::error_code::invalid_argument, "not built")};
    int status = 0;
    const auto b0 = std::chrono::steady_clock::now();
    if (!build(a.positional[0], pts, &tri, "bench-locate", status)) return status;
    const double build_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - b0).count();
    std::string err;
    if (!read_points(a.positional[1], qs, err)) {
        std::fprintf(stderr, "loco bench-locate: %s\n", err.c_str());
        return loco_cli::exit_usage;
    }
    if (qs.empty()) return loco_cli::usage_error("bench-locate", "the QUERIES file has no points");
    const bool previous = hint_mode == "previous";
    const tri_type& t = *tri;
    // Untimed pass: warms caches and counts outcomes.
    long inside = 0, clamped = 0, steps = 0;
    double sink = 0;
    int hint = -1;
    for (const auto& q : qs) {
        const auto loc = t.locate(q, previous ? hint : -1);
        hint = loc.cell;
        inside += loc.status == loco::geometry::locate_status::inside;
        clamped += loc.status == loco::geometry::locate_status::clamped;
        steps += loc.steps;
        sink += loc.weights[0];
    }
    std::vector<double> ns(static_cast<std::size_t>(repeat));
    for (int r = 0; r < repeat; ++r) {
        hint = -1;
        const auto t0 = std::chrono::steady_clock::now();
        for (const auto& q : qs) {
            const auto loc = t.locate(q, previous ? hint : -1);
            hint = loc.cell;
            sink += loc.weights[0];
        }
        const auto t1 = std::chrono::steady_clock::now();
        ns[static_cast<std::size_t>(r)] = std::chrono::duration<double, std::nano>(t1 - t0).count() / static_cast<double>(qs.size());
    }
    std::vector<double> sorted = ns;
    std::sort(sorted.begin(), sorted.end());
    const double median = sorted.size() % 2 ? sorted[sorted.size() / 2]
                                            : 0.5 * (sorted[sorted.size() / 2 - 1] + sorted[sorted.size() / 2]);
    loco_cli::json_object o;
    o.add("points", static_cast<unsigned long>(pts.size()))
        .add("vertices", static_cast<unsigned long>(t.vertex_count()))
        .add("dim", t.dimension())
        .add("cells", static_cast<unsigned long>(t.cell_count()))
        .add("queries", static_cast<unsigned long>(qs.size()))
        .add("hint", hint_mode)
        .add("repeat", repeat)
        .add("median_ns_per_query", median)
        .add("min_ns_per_query", sorted.front())
        .add("inside", inside)
        .add("clamped", clamped)
        .add("mean_steps", static_cast<double>(steps) / static_cast<double>(qs.size()))
        .add("build_ms", build_ms);
    o.print();
    if (!std::isfinite(sink)) std::fprintf(stderr, "\n");  // keeps the timed loop observable
    return loco_cli::exit_ok;
}

std::string help_with_format(const char* h) { return std::string(h) + k_points_format; }
const std::string g_delaunay_help = help_with_format(k_delaunay_help);
const std::string g_locate_help = help_with_format(k_locate_help);
const std::string g_bench_help = help_with_format(k_bench_help);

}  // namespace

LOCO_CLI_COMMAND("delaunay", "delaunay POINTS [--verify]", g_delaunay_help.c_str(), run_delaunay);
LOCO_CLI_COMMAND("locate", "locate POINTS QUERIES", g_locate_help.c_str(), run_locate);
LOCO_CLI_COMMAND("bench-locate", "bench-locate POINTS QUERIES [--hint previous|none] [--repeat N]", g_bench_help.c_str(),
                 run_bench_locate);
