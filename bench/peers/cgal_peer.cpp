// CGAL's side of the peer benchmark: CGAL::Delaunay_triangulation_3 over Exact_predicates_inexact_constructions_kernel
// (exact predicates, double constructions), default (compact) location policy. Build: insert(first, last) of the
// points (CGAL's own spatial sort inside). Locate: locate(p, hint cell) (hinted) or locate(p) (cold: CGAL starts at
// its infinite cell), then the barycentric weights from the cell's four vertices by Cramer's rule in double, the
// same arithmetic loco's weights reduce to. The only translation unit that includes CGAL.
#include "peer.hpp"

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>
#include <CGAL/version.h>

#include <algorithm>
#include <utility>

namespace loco_peers {
namespace {

using kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using vertex_base = CGAL::Triangulation_vertex_base_with_info_3<int, kernel>;  // info = input index (cross-check)
using tds = CGAL::Triangulation_data_structure_3<vertex_base, CGAL::Delaunay_triangulation_cell_base_3<kernel>>;
using delaunay = CGAL::Delaunay_triangulation_3<kernel, tds>;
using point = kernel::Point_3;

// Barycentric weights of q in the tetrahedron (a, b, c, d); returns w0 + w3 for the sink, writes all four if w.
inline double weights(const point& a, const point& b, const point& c, const point& d, const point3& q, double* w) {
    const double e1[3] = {b.x() - a.x(), b.y() - a.y(), b.z() - a.z()};
    const double e2[3] = {c.x() - a.x(), c.y() - a.y(), c.z() - a.z()};
    const double e3[3] = {d.x() - a.x(), d.y() - a.y(), d.z() - a.z()};
    const double r[3] = {q[0] - a.x(), q[1] - a.y(), q[2] - a.z()};
    const double n23[3] = {e2[1] * e3[2] - e2[2] * e3[1], e2[2] * e3[0] - e2[0] * e3[2], e2[0] * e3[1] - e2[1] * e3[0]};
    const double vol = e1[0] * n23[0] + e1[1] * n23[1] + e1[2] * n23[2];
    const double inv = 1.0 / vol;
    const double w1 = (r[0] * n23[0] + r[1] * n23[1] + r[2] * n23[2]) * inv;
    const double n3r[3] = {r[1] * e3[2] - r[2] * e3[1], r[2] * e3[0] - r[0] * e3[2], r[0] * e3[1] - r[1] * e3[0]};
    const double w2 = (e1[0] * n3r[0] + e1[1] * n3r[1] + e1[2] * n3r[2]) * inv;
    const double n2r[3] = {e2[1] * r[2] - e2[2] * r[1], e2[2] * r[0] - e2[0] * r[2], e2[0] * r[1] - e2[1] * r[0]};
    const double w3 = (e1[0] * n2r[0] + e1[1] * n2r[1] + e1[2] * n2r[2]) * inv;
    const double w0 = 1.0 - w1 - w2 - w3;
    if (w) w[0] = w0, w[1] = w1, w[2] = w2, w[3] = w3;
    return w0 + w3;
}

class cgal_peer final : public peer {
public:
    std::string name() const override { return std::string("CGAL ") + CGAL_VERSION_STR; }
    std::string details() const override {
        return "Delaunay_triangulation_3<Epick>: insert(range), locate(p, hint) + weights by Cramer's rule";
    }

    double build(const std::vector<point3>& pts, int times) override {
        std::vector<std::pair<point, int>> in;  // converted outside the timed region
        in.reserve(pts.size());
        for (std::size_t i = 0; i < pts.size(); ++i) in.emplace_back(point(pts[i][0], pts[i][1], pts[i][2]), static_cast<int>(i));
        const double t0 = thread_seconds();
        for (int i = 0; i < times; ++i) {
            m_dt.clear();
            m_dt.insert(in.begin(), in.end());
        }
        const double t1 = thread_seconds();
        return (t1 - t0) / times;
    }

    std::size_t cell_count() const override { return m_dt.number_of_finite_cells(); }

    located locate_one(const point3& q) const override {
        located r;
        delaunay::Locate_type lt;
        int li, lj;
        const auto c = m_dt.locate(point(q[0], q[1], q[2]), lt, li, lj);
        if (lt == delaunay::OUTSIDE_CONVEX_HULL || lt == delaunay::OUTSIDE_AFFINE_HULL || m_dt.is_infinite(c)) return r;
        r.inside = true;
        double w[4];
        weights(c->vertex(0)->point(), c->vertex(1)->point(), c->vertex(2)->point(), c->vertex(3)->point(), q, w);
        std::array<std::pair<int, double>, 4> vw;
        for (int i = 0; i < 4; ++i) vw[static_cast<std::size_t>(i)] = {c->vertex(i)->info(), w[i]};
        std::sort(vw.begin(), vw.end());
        for (std::size_t i = 0; i < 4; ++i) r.vertices[i] = vw[i].first, r.weights[i] = vw[i].second;
        return r;
    }

    double locate(const std::vector<point3>& qs, bool hinted, int passes, double& sink) const override {
        double acc = 0;
        delaunay::Cell_handle hint;
        const double t0 = thread_seconds();
        for (int p = 0; p < passes; ++p)
            for (const point3& q : qs) {
                const point pq(q[0], q[1], q[2]);
                const auto c = hinted ? m_dt.locate(pq, hint) : m_dt.locate(pq);
                hint = c;
                acc += weights(c->vertex(0)->point(), c->vertex(1)->point(), c->vertex(2)->point(), c->vertex(3)->point(), q, nullptr);
            }
        const double t1 = thread_seconds();
        sink += acc;
        return (t1 - t0) * 1e9 / (static_cast<double>(qs.size()) * passes);
    }

private:
    delaunay m_dt;
};

}  // namespace

std::unique_ptr<peer> make_cgal_peer() { return std::make_unique<cgal_peer>(); }

}  // namespace loco_peers
