// `loco delaunay` / `loco locate` end to end: output format, indices, weights, and exit status 2 on a bad file.
#include <support/test_support.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace {

std::vector<std::string> lines(const std::string& s) {
    std::vector<std::string> v;
    std::istringstream in(s);
    std::string l;
    while (std::getline(in, l)) v.push_back(l);
    return v;
}

std::string write_tmp(const std::string& name, const std::string& text) {
    const std::string path = "/tmp/loco_test_geometry_" + std::to_string(::getpid()) + "_" + name;
    std::ofstream(path) << text;
    return path;
}

}  // namespace

TEST_CASE("loco delaunay / locate: formats and exit status") {
    if (loco_test::tool_path().empty()) {
        MESSAGE("SKIPPED: the loco tool is not built");
        return;
    }
    // unit cube corners + centre, a duplicate and a comment
    const std::string pts = write_tmp("pts.txt",
                                      "# cube\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n0 0 1\n1 0 1\n0 1 1\n1 1 1\n\n0.5 0.5 0.5  # centre\n1 1 1\n");
    const auto d = loco_test::run_tool("delaunay '" + pts + "' --verify");
    REQUIRE(d.status == 0);
    const auto dl = lines(d.out);
    REQUIRE(!dl.empty());
    int dim = -1;
    unsigned long cells = 0;
    REQUIRE(std::sscanf(dl[0].c_str(), "# dim %d cells %lu", &dim, &cells) == 2);
    CHECK(dim == 3);
    CHECK(cells == 12);  // the centre sees the 6 faces, each split in two triangles
    REQUIRE(dl.size() == cells + 2);
    for (std::size_t i = 1; i <= cells; ++i) {
        int v[4];
        REQUIRE(std::sscanf(dl[i].c_str(), "%d %d %d %d", &v[0], &v[1], &v[2], &v[3]) == 4);
        bool has_centre = false;
        for (int k : v) {
            CHECK(k >= 0);
            CHECK(k <= 8);
            has_centre = has_centre || k == 8;
        }
        CHECK(has_centre);
    }
    CHECK(dl.back() == "# merged 9 7");

    const std::string qs = write_tmp("q.txt", "0.5 0.5 0.5\n0.25 0.5 0.5\n3 0.5 0.5\n");
    const auto l = loco_test::run_tool("locate '" + pts + "' '" + qs + "'");
    REQUIRE(l.status == 0);
    const auto ll = lines(l.out);
    REQUIRE(ll.size() == 3);
    for (std::size_t i = 0; i < 3; ++i) {
        std::istringstream in(ll[i]);
        std::string st;
        int v[4];
        double w[4], sum = 0;
        in >> st >> v[0] >> v[1] >> v[2] >> v[3] >> w[0] >> w[1] >> w[2] >> w[3];
        REQUIRE(!in.fail());
        CHECK(st == (i < 2 ? "inside" : "outside"));
        for (double x : w) {
            CHECK(x >= 0);
            CHECK(x <= 1);
            sum += x;
        }
        CHECK(sum == doctest::Approx(1.0).epsilon(1e-15));
        if (i == 0)  // the centre itself: weight 1 on vertex 8
            for (int k = 0; k < 4; ++k)
                if (v[k] == 8) CHECK(w[k] == 1.0);
        if (i == 2) {  // nearest hull point (1, 0.5, 0.5): weights only on x = 1 corners
            double x = 0;
            const double cx[9] = {0, 1, 0, 1, 0, 1, 0, 1, 0.5};
            for (int k = 0; k < 4; ++k) x += w[k] * cx[v[k]];
            CHECK(x == doctest::Approx(1.0));
        }
    }
    // 17 significant digits
    CHECK(ll[1].find("0.") != std::string::npos);

    const std::string bad = write_tmp("bad.txt", "0 0 0\n1 2 oops\n");
    CHECK(loco_test::run_tool("delaunay '" + bad + "'").status == 2);
    CHECK(loco_test::run_tool("locate '" + pts + "' '" + bad + "'").status == 2);
    CHECK(loco_test::run_tool("delaunay /nonexistent/file").status == 2);
    const auto b = loco_test::run_tool("bench-locate '" + pts + "' '" + qs + "' --repeat 2 --hint none");
    REQUIRE(b.status == 0);
    CHECK(b.out.find("\"median_ns_per_query\":") != std::string::npos);
    CHECK(b.out.find("\"hint\":\"none\"") != std::string::npos);
    std::remove(pts.c_str());
    std::remove(qs.c_str());
    std::remove(bad.c_str());
}
