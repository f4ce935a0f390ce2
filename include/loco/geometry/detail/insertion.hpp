// Incremental Delaunay construction (private to loco::geometry): Bowyer-Watson insertion into a triangulation with
// an infinite vertex, from an initial simplex.
//
// Each point is located by an exact visibility walk from the previous insertion (walk.hpp); its conflict region
// (the cells whose circumsphere holds it, with the symbolic perturbation of predicates.hpp breaking ties) is found
// by a search over neighbours with per-cell marks (no sets; the semi-static in-sphere filter first), and replaced
// by the star of the new vertex over the region's boundary. In 3D the new cells are linked through a small table of
// directed cavity-boundary edges; lower dimensions and huge cavities link them by turning around their ridges
// through the dead conflict cells. Dead cells are reused by later insertions and dropped by compact.
#ifndef LOCO_GEOMETRY_DETAIL_INSERTION_HPP
#define LOCO_GEOMETRY_DETAIL_INSERTION_HPP

#include <loco/core/rng.hpp>
#include <loco/core/strict_fp.hpp>
#include <loco/geometry/detail/cell_complex.hpp>
#include <loco/geometry/detail/subspace.hpp>
#include <loco/geometry/detail/walk.hpp>
#include <loco/geometry/predicates.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace loco::geometry::detail {

// First D+1 affinely independent vertices in subspace coordinates (exact), or false.
template <int D>
inline bool find_simplex(const cell_complex& cx, int* s) {
    const std::size_t nv = cx.pts.size();
    s[0] = 0;
    int found = 1;
    std::size_t i = 1;
    if constexpr (D >= 1) {
        for (; i < nv && found < 2; ++i)
            if (cx.pts[i] != cx.pts[0]) s[found++] = static_cast<int>(i);
    }
    if constexpr (D >= 2) {
        for (; i < nv && found < 3; ++i)
            if (D == 2 ? orient2d(cx.P(s[0]), cx.P(s[1]), cx.pts[i].data()) != 0
                       : !collinear_exact(cx.P(s[0]), cx.P(s[1]), cx.pts[i].data()))
                s[found++] = static_cast<int>(i);
    }
    if constexpr (D >= 3) {
        for (; i < nv && found < 4; ++i)
            if (orient3d(cx.P(s[0]), cx.P(s[1]), cx.P(s[2]), cx.pts[i].data()) != 0) s[found++] = static_cast<int>(i);
    }
    return found == D + 1;
}

struct edge_slot {
    int u, w, c, j;  // directed edge u -> w (vertex ids, -1 = infinite vertex; u = k_empty_slot: free) of new
                     // cell c, facet j; w = k_empty_slot once matched
};
constexpr int k_empty_slot = -2;
// Build-time workspace.
struct workspace {
    // Per cell: 0 untested, 1 in conflict, 2 tested and not in conflict. Reset as the insertion ends
    // (out cells in pass 1, conflict cells when their slot is reused), so no epoch is needed.
    std::vector<std::uint8_t> mark;
    std::vector<int> stack, conflict, free_cells;
    std::vector<std::pair<int, int>> boundary;  // (conflict cell, facet index): the first nbf entries
    std::size_t nbf = 0;
    std::vector<int> created;                   // new cell of each boundary facet, same order
    // D = 3 star linking (link_star3): open-addressing table of directed cavity-boundary edges and the slots
    // written during the current insertion.
    std::vector<edge_slot> edge;
    std::vector<int> edge_used;
    // Small vertex sets (at most k_pair_max vertices): the directed edges indexed directly by their vertex pair
    // instead (entry (u + 1) * pair_stride + w + 1: the new cell owning u -> w, -1 = none; no hashing, no
    // probing); empty when the hash table is used.
    std::vector<int> pair;
    std::size_t pair_stride = 0;
    splitmix64 rng;
};

// Links the new cells of one D = 3 insertion to each other (their facets through the new vertex). The cavity
// boundary is a triangulated sphere: new cell N (built on boundary facet (c, i), N.v[i] = the new vertex) meets,
// across its facet j != i, the new cell on the other boundary triangle holding the edge of N's two remaining
// vertices. Oriented: with (j, i, a, b) an even permutation, N owns the directed edge N.v[a] -> N.v[b] and its
// neighbour the reverse one (adjacent cells induce opposite orientations on their common facet), so a small
// open-addressing table of directed edges finds every neighbour: each edge first looks for its reverse (found:
// both cells are linked; else the edge is stored until its reverse comes), and the stored slots are emptied
// again at the end. Returns false when the cavity has more than k_star_max boundary facets or (never for a
// valid cavity) an edge is left without its reverse: the caller then turns around ridges for the facets still
// unlinked (links set here are correct).
constexpr std::size_t k_star_max = 160, k_star_slots = 1024;
inline std::uint32_t edge_hash(int u, int w) noexcept {
    return (static_cast<std::uint32_t>(u) * 0x9E3779B1u + static_cast<std::uint32_t>(w) * 0x85EBCA77u) >> 22;
}
constexpr std::size_t k_pair_max = 128;  // (128 + 1)^2 ints: 66 KB at most
inline bool link_star3(cell_complex& cx, workspace& ws) {
    // For the t-th facet j != i of a new cell (j = k_j[i][t]): (a, b) = k_ab[i][t] with {a, b} = {0..3} \ {i, j}
    // and (j, i, a, b) even (fixed trip counts: a branch on j == i mispredicts, the new vertex's slot i varies).
    static constexpr int k_j[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};
    static constexpr int k_ab[4][3][2] = {{{3, 2}, {1, 3}, {2, 1}},
                                          {{2, 3}, {3, 0}, {0, 2}},
                                          {{3, 1}, {0, 3}, {1, 0}},
                                          {{1, 2}, {2, 0}, {0, 1}}};
    const std::size_t nb = ws.nbf;
    if (nb > k_star_max) return false;
    if (!ws.pair.empty()) {  // direct pair table: same two passes
        int* tab = ws.pair.data();
        int* used = ws.edge_used.data();
        const std::size_t st = ws.pair_stride;
        auto slot = [st](int u, int w) noexcept {
            return static_cast<std::size_t>(u + 1) * st + static_cast<std::size_t>(w + 1);
        };
        int nu = 0;
        for (std::size_t b = 0; b < nb; ++b) {
            const int nc = ws.created[b], i = ws.boundary[b].second;
            const cell& N = cx.cells[idx(nc)];
            for (int t = 0; t < 3; ++t) {
                const std::size_t h = slot(N.v[k_ab[i][t][0]], N.v[k_ab[i][t][1]]);
                tab[h] = nc;
                used[nu++] = static_cast<int>(h);
            }
        }
        bool ok = true;
        for (std::size_t b = 0; b < nb && ok; ++b) {
            const int nc = ws.created[b], i = ws.boundary[b].second;
            cell& N = cx.cells[idx(nc)];
            for (int t = 0; t < 3; ++t) {
                const int m = tab[slot(N.v[k_ab[i][t][1]], N.v[k_ab[i][t][0]])];
                if (m < 0) {
                    ok = false;
                    break;
                }
                N.n[k_j[i][t]] = m;
            }
        }
        for (int k = 0; k < nu; ++k) tab[used[k]] = -1;
        return ok;
    }
    constexpr std::uint32_t mask = k_star_slots - 1;
    edge_slot* tab = ws.edge.data();
    int* used = ws.edge_used.data();
    int nu = 0;
    for (std::size_t b = 0; b < nb; ++b) {  // every directed edge in
        const int nc = ws.created[b], i = ws.boundary[b].second;
        const cell& N = cx.cells[idx(nc)];
        for (int t = 0; t < 3; ++t) {
            const int u = N.v[k_ab[i][t][0]], w = N.v[k_ab[i][t][1]];
            std::uint32_t h = edge_hash(u, w);
            while (tab[h].u != k_empty_slot) h = (h + 1) & mask;
            tab[h] = edge_slot{u, w, nc, k_j[i][t]};
            used[nu++] = static_cast<int>(h);
        }
    }
    bool ok = true;
    for (std::size_t b = 0; b < nb && ok; ++b) {  // each cell finds its neighbours through the reverse edges
        const int nc = ws.created[b], i = ws.boundary[b].second;
        cell& N = cx.cells[idx(nc)];
        for (int t = 0; t < 3; ++t) {
            const int u = N.v[k_ab[i][t][0]], w = N.v[k_ab[i][t][1]];
            std::uint32_t h = edge_hash(w, u);
            while (!(tab[h].u == w && tab[h].w == u) && tab[h].u != k_empty_slot) h = (h + 1) & mask;
            if (tab[h].u == k_empty_slot) {
                ok = false;
                break;
            }
            N.n[k_j[i][t]] = tab[h].c;
        }
    }
    for (int k = 0; k < nu; ++k) tab[used[k]].u = k_empty_slot;
    return ok;
}

// Is vertex p in conflict with cell c: strictly inside its circumsphere (symbolically perturbed), or, for an
// infinite cell, beyond its hull facet?
template <int D>
inline bool in_conflict(const cell_complex& cx, int c, int p) {
    const cell& C = cx.cells[idx(c)];
    if constexpr (D == 3) {  // finite cell (no vertex id < 0): the semi-static filter inline (insphere, called by
                             // in_sphere_sos below, starts with Shewchuk's filter)
        if ((C.v[0] | C.v[1] | C.v[2] | C.v[3]) >= 0) {
            double det;
            if (insphere_filter_semi(cx.P(C.v[0]), cx.P(C.v[1]), cx.P(C.v[2]), cx.P(C.v[3]), cx.P(p), det))
                return det < 0;
        }
    }
    const int k = inf_pos<D>(C);
    if (k < 0) {
        const double* pts[D + 2];
        int ids[D + 2];
        for (int i = 0; i <= D; ++i) pts[i] = cx.P(C.v[i]), ids[i] = C.v[i];
        pts[D + 1] = cx.P(p);
        ids[D + 1] = p;
        return in_sphere_sos<D>(pts, ids);
    }
    const int o = cx.orient_with<D>(C, k, cx.P(p));
    if (o != 0) return o > 0;
    return in_conflict<D>(cx, C.n[k], p);  // on the hull facet's plane: same verdict as the finite cell behind it
}

inline int new_cell(cell_complex& cx, workspace& ws) {
    if (!ws.free_cells.empty()) {
        const int c = ws.free_cells.back();
        ws.free_cells.pop_back();
        return c;
    }
    cx.cells.push_back(cell{});
    ws.mark.push_back(0);
    return static_cast<int>(cx.cells.size() - 1);
}

// Inserts vertex p: its conflict region is grown from the cell the walk from `start` ends in, then replaced by the
// star of p over the region's boundary; `last` is set to one of the new cells (the next walk's start).
template <int D>
inline void insert(cell_complex& cx, int p, int start, workspace& ws, int& last) {
    const int c0 = walk_exact<D>(cx, cx.P(p), start, ws.rng);
    constexpr std::uint8_t s_in = 1, s_out = 2;
    ws.stack.clear();
    ws.conflict.clear();
    ws.nbf = 0;
    ws.stack.push_back(c0);
    ws.conflict.push_back(c0);
    ws.mark[idx(c0)] = s_in;
    while (!ws.stack.empty()) {
        const int c = ws.stack.back();
        ws.stack.pop_back();
        if (ws.boundary.size() < ws.nbf + 4) ws.boundary.resize(2 * ws.boundary.size() + 64);
        // The untested neighbours first, then their tests (independent of each other: their loads overlap),
        // then the verdicts.
        int cand[D + 1], cand_i[D + 1], nc = 0;
        for (int i = 0; i <= D; ++i) {
            const int nb = cx.cells[idx(c)].n[i];
            const std::uint8_t m = ws.mark[idx(nb)];
            if (m == s_in) continue;
            if (m == s_out) {
                ws.boundary[ws.nbf++] = {c, i};
                continue;
            }
            cand[nc] = nb;
            cand_i[nc++] = i;
        }
        bool hit[D + 1];
        for (int k = 0; k < nc; ++k) hit[k] = in_conflict<D>(cx, cand[k], p);
        for (int k = 0; k < nc; ++k) {
            const int nb = cand[k];
            if (hit[k]) {
                ws.mark[idx(nb)] = s_in;
                ws.stack.push_back(nb);
                ws.conflict.push_back(nb);
            } else {
                ws.mark[idx(nb)] = s_out;
                ws.boundary[ws.nbf++] = {c, cand_i[k]};
            }
        }
    }
    // Pass 1: one new cell per boundary facet (c, i): c's vertices with v[i] = p, linked to the outside cell;
    // the dead conflict cell c keeps the new cell's id, encoded as -2 - id, in n[i] (CGAL's "create_star" in
    // two passes; the encoding tells a boundary facet from a conflict neighbour without the marks).
    ws.created.clear();
    for (std::size_t b = 0; b < ws.nbf; ++b) {
        const auto& bf = ws.boundary[b];
        const int c = bf.first, i = bf.second;
        const int nc = new_cell(cx, ws);
        ws.mark[idx(nc)] = 0;
        cell& N = cx.cells[idx(nc)];
        cell& C = cx.cells[idx(c)];
        const int out = C.n[i];
        ws.mark[idx(out)] = 0;
        for (int k = 0; k < 4; ++k) N.v[k] = C.v[k], N.n[k] = -1;
        N.v[i] = p;
        N.n[i] = out;
        cell& O = cx.cells[idx(out)];
        for (int k = 0; k <= D; ++k) O.n[k] = O.n[k] == c ? nc : O.n[k];
        C.n[i] = -2 - nc;
        ws.created.push_back(nc);
    }
    // Pass 2: the neighbour of new cell N (from boundary facet (c, i)) across its facet j != i is the new cell
    // on the other boundary facet holding the ridge r = c's vertices other than v[i], v[j]: found by turning
    // around r through the conflict region. At each step the walk crosses the facet of `cur` opposite
    // cur.v[k], which holds r and the vertex x. A cell entered around r holds r, x and one more vertex z: the
    // xor of its vertices with r and x (branch-free).
    auto index_of = [](const cell& U, int v) noexcept {
        int r = 0;
        for (int t = 1; t <= D; ++t) r += (U.v[t] == v) ? t : 0;
        return r;
    };
    bool linked = false;
    if constexpr (D == 3) linked = link_star3(cx, ws);
    if (linked) last = ws.created.back();
    for (std::size_t b = 0; !linked && b < ws.nbf; ++b) {
        const int c = ws.boundary[b].first, i = ws.boundary[b].second, nc = ws.created[b];
        for (int j = 0; j <= D; ++j) {
            if (j == i || cx.cells[idx(nc)].n[j] >= 0) continue;
            const cell& C = cx.cells[idx(c)];
            int rx = 0;  // xor of the ridge vertices
            for (int t = 0; t <= D; ++t) rx ^= (t != i && t != j) ? C.v[t] : 0;
            int cur = c, k = j, x = C.v[i];
            for (;;) {
                const cell& U = cx.cells[idx(cur)];
                const int nb = U.n[k];
                if (nb < 0) {  // boundary facet (cur, k): -2 - nb is the new cell built on it
                    const int m = -2 - nb;
                    cx.cells[idx(nc)].n[j] = m;
                    cx.cells[idx(m)].n[index_of(U, x)] = nc;
                    break;
                }
                const cell& B = cx.cells[idx(nb)];
                int z = rx ^ x;
                for (int t = 0; t <= D; ++t) z ^= B.v[t];
                k = index_of(B, x);
                cur = nb;
                x = z;
            }
        }
        last = nc;
    }
    for (int c : ws.conflict) {
        cx.cells[idx(c)].v[0] = -2;  // dead
        ws.free_cells.push_back(c);
    }
}

// compact() for D = 3 in place, touching only the cells that move: finite cells keep their slots except those
// beyond the final finite count, which fill the holes (dead or infinite slots) below it; infinite cells follow
// in slot order. Every link to a moved cell is found through the moved cell's own neighbours (links are
// symmetric) and rewritten before anything moves, so all ids read are old ones.
inline void compact3(cell_complex& cx) {
    const std::size_t total = cx.cells.size();
    auto dead = [&](std::size_t c) noexcept { return cx.cells[c].v[0] == -2; };
    auto finite = [&](std::size_t c) noexcept {
        const cell& C = cx.cells[c];
        return (C.v[0] | C.v[1] | C.v[2] | C.v[3]) >= 0;
    };
    std::size_t nf = 0;
    for (std::size_t c = 0; c < total; ++c) nf += finite(c) ? 1u : 0u;
    std::vector<int> holes, movers, infinite_cells;
    for (std::size_t c = 0; c < total; ++c) {
        if (dead(c)) {
            if (c < nf) holes.push_back(static_cast<int>(c));
        } else if (!finite(c)) {
            infinite_cells.push_back(static_cast<int>(c));
            if (c < nf) holes.push_back(static_cast<int>(c));
        } else if (c >= nf) {
            movers.push_back(static_cast<int>(c));
        }
    }
    // old id -> new id of every moved cell (movers into holes in order, infinite cells after the finite ones)
    std::vector<std::pair<int, int>> moved;
    moved.reserve(movers.size() + infinite_cells.size());
    for (std::size_t k = 0; k < movers.size(); ++k) moved.emplace_back(movers[k], holes[k]);
    for (std::size_t k = 0; k < infinite_cells.size(); ++k)
        moved.emplace_back(infinite_cells[k], static_cast<int>(nf + k));
    struct fix {
        int cell, slot, value;
    };
    std::vector<fix> fixes;
    fixes.reserve(4 * moved.size());
    for (const auto& mv : moved) {
        const cell& X = cx.cells[idx(mv.first)];
        for (int k = 0; k < 4; ++k) {
            const cell& Y = cx.cells[idx(X.n[k])];
            int j = 0;
            while (j < 3 && Y.n[j] != mv.first) ++j;  // always found: links are symmetric
            fixes.push_back(fix{X.n[k], j, mv.second});
        }
    }
    for (const auto& f : fixes) cx.cells[idx(f.cell)].n[f.slot] = f.value;
    std::vector<cell> inf_copy;
    inf_copy.reserve(infinite_cells.size());
    for (int c : infinite_cells) inf_copy.push_back(cx.cells[idx(c)]);
    for (std::size_t k = 0; k < movers.size(); ++k) cx.cells[idx(holes[k])] = cx.cells[idx(movers[k])];
    cx.cells.resize(nf + inf_copy.size());
    for (std::size_t k = 0; k < inf_copy.size(); ++k) cx.cells[nf + k] = inf_copy[k];
    cx.finite = nf;
}

// Drops the dead cells and numbers the finite cells first: cells [0, finite) finite, then the infinite ones.
template <int D>
inline void compact(cell_complex& cx) {
    if constexpr (D == 3) {
        compact3(cx);
        return;
    }
    std::vector<int> remap(cx.cells.size(), -1);
    int next = 0;
    for (std::size_t c = 0; c < cx.cells.size(); ++c)
        if (cx.cells[c].v[0] != -2 && inf_pos<D>(cx.cells[c]) < 0) remap[c] = next++;
    cx.finite = static_cast<std::size_t>(next);
    for (std::size_t c = 0; c < cx.cells.size(); ++c)
        if (cx.cells[c].v[0] != -2 && inf_pos<D>(cx.cells[c]) >= 0) remap[c] = next++;
    std::vector<cell> out(static_cast<std::size_t>(next));
    for (std::size_t c = 0; c < cx.cells.size(); ++c) {
        if (remap[c] < 0) continue;
        cell x = cx.cells[c];
        for (int k = 0; k <= D; ++k) x.n[k] = remap[idx(x.n[k])];
        for (int k = D + 1; k < 4; ++k) x.v[k] = -1, x.n[k] = -1;
        out[idx(remap[c])] = x;
    }
    cx.cells.swap(out);
}

// The initial simplex s (D + 1 affinely independent vertex ids) and its D + 1 infinite cells, linked by matching
// facets.
template <int D>
inline void make_initial_cells(cell_complex& cx, const int* s) {
    cx.cells.clear();
    cell f{};
    for (int k = 0; k < 4; ++k) f.v[k] = -1, f.n[k] = -1;
    for (int k = 0; k <= D; ++k) f.v[k] = s[k];
    if (cx.orient_with<D>(f, 0, cx.P(f.v[0])) < 0) std::swap(f.v[0], f.v[1]);
    cx.cells.push_back(f);
    for (int i = 0; i <= D; ++i) {
        cell g = f;
        g.v[i] = k_inf;
        std::swap(g.v[0], g.v[1]);
        cx.cells.push_back(g);
    }
    for (std::size_t a = 0; a < cx.cells.size(); ++a)
        for (int i = 0; i <= D; ++i) {
            if (cx.cells[a].n[i] >= 0) continue;
            int fa[3], na = 0;
            for (int k = 0; k <= D; ++k)
                if (k != i) fa[na++] = cx.cells[a].v[k];
            sort_small(fa, na);
            for (std::size_t b = a + 1; b < cx.cells.size() && cx.cells[a].n[i] < 0; ++b)
                for (int j = 0; j <= D; ++j) {
                    int fb[3], nb = 0;
                    for (int k = 0; k <= D; ++k)
                        if (k != j) fb[nb++] = cx.cells[b].v[k];
                    sort_small(fb, nb);
                    if (std::equal(fa, fa + na, fb)) {
                        cx.cells[a].n[i] = static_cast<int>(b);
                        cx.cells[b].n[j] = static_cast<int>(a);
                        break;
                    }
                }
        }
}

// Inserts the vertices `order` (ids of cx.pts, none of the initial simplex's) into the initial cells one by one,
// each located by an exact walk from the cell created last, then compacts the cells. `seed` seeds the walks' face
// choices.
template <int D>
inline void insert_all(cell_complex& cx, const std::vector<int>& order, std::uint64_t seed) {
    workspace ws;
    ws.rng = splitmix64(seed ^ 0x5bd1e995ull);
    ws.stack.reserve(256);  // small builds: no regrowth of the per-insertion buffers
    ws.conflict.reserve(256);
    ws.free_cells.reserve(256);
    ws.created.reserve(256);
    ws.boundary.resize(256);
    ws.mark.assign(cx.cells.size(), std::uint8_t{0});
    if constexpr (D == 3) {
        if (cx.pts.size() <= k_pair_max) {
            ws.pair_stride = cx.pts.size() + 1;
            ws.pair.assign(ws.pair_stride * ws.pair_stride, -1);
        } else {
            ws.edge.assign(k_star_slots, edge_slot{k_empty_slot, k_empty_slot, 0, 0});
        }
        ws.edge_used.assign(3 * k_star_max, 0);
    }
    cx.cells.reserve(cx.pts.size() * (D == 3 ? 7 : D == 2 ? 2 : 1) + 16);
    ws.mark.reserve(cx.cells.capacity());
    int last = 0;
    for (int p : order) insert<D>(cx, p, last, ws, last);
    compact<D>(cx);
}

}  // namespace loco::geometry::detail

#endif
