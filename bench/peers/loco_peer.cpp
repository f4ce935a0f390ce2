// loco's side of the peer benchmark: loco::geometry::triangulation<double>, locate(query, hint) (the walk and the
// barycentric weights in one call), built from the points as given.
#include "peer.hpp"

#include <loco/core/span.hpp>
#include <loco/geometry/triangulation.hpp>

#include <algorithm>
#include <utility>

namespace loco_peers {
namespace {

using tri_type = loco::geometry::triangulation<double>;

class loco_peer final : public peer {
public:
    std::string name() const override { return "loco"; }
    std::string details() const override { return "geometry::triangulation<double>: build, locate(q, hint) with weights"; }

    double build(const std::vector<point3>& pts, int times) override {
        const loco::span<const point3> in(pts.data(), pts.size());
        const double t0 = thread_seconds();
        for (int i = 0; i < times; ++i) {
            auto t = tri_type::build(in);
            if (i + 1 == times) m_tri = std::move(t).value();
        }
        const double t1 = thread_seconds();
        return (t1 - t0) / times;
    }

    std::size_t cell_count() const override { return m_tri.cell_count(); }

    located locate_one(const point3& q) const override {
        const auto loc = m_tri.locate(q);
        located r;
        r.inside = loc.status == loco::geometry::locate_status::inside;
        std::array<std::pair<int, double>, 4> vw;
        for (std::size_t i = 0; i < 4; ++i) vw[i] = {loc.vertices[i], loc.weights[i]};
        std::sort(vw.begin(), vw.end());
        for (std::size_t i = 0; i < 4; ++i) r.vertices[i] = vw[i].first, r.weights[i] = vw[i].second;
        return r;
    }

    double locate(const std::vector<point3>& qs, bool hinted, int passes, double& sink) const override {
        double acc = 0;
        int hint = -1;
        const double t0 = thread_seconds();
        for (int p = 0; p < passes; ++p)
            for (const point3& q : qs) {
                const auto loc = m_tri.locate(q, hinted ? hint : -1);
                hint = loc.cell;
                acc += loc.weights[0] + loc.weights[3];
            }
        const double t1 = thread_seconds();
        sink += acc;
        return (t1 - t0) * 1e9 / (static_cast<double>(qs.size()) * passes);
    }

private:
    tri_type m_tri;
};

}  // namespace

std::unique_ptr<peer> make_loco_peer() { return std::make_unique<loco_peer>(); }

}  // namespace loco_peers
