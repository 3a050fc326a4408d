#include "mesh/alpha_shape.hpp"

#include <algorithm>
#include <limits>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include "mesh/tet_geometry.hpp"

namespace frana::mesh {

real mean_shortest_edge(std::span<const Vec3> x, const TetMesh& mesh, std::vector<real>& shortest) {
    shortest.assign(x.size(), std::numeric_limits<real>::infinity());
    for (const Tet& t : mesh.tets) {
        const auto e = squared_edges(x[t[0]], x[t[1]], x[t[2]], x[t[3]]);
        for (int k = 0; k < 6; ++k) {
            const index_t a = t[tet_edges[k][0]], b = t[tet_edges[k][1]];
            shortest[a] = std::min(shortest[a], e[k]);
            shortest[b] = std::min(shortest[b], e[k]);
        }
    }
    real sum = 0;
    index_t n = 0;
    for (real s : shortest)
        if (s < std::numeric_limits<real>::infinity()) {
            sum += std::sqrt(s);
            ++n;
        }
    return n > 0 ? sum / n : 0;
}

bool splash_velocities(const std::array<Vec3, 4>& x, const std::array<Vec3, 4>& v) {
    if (!(volume_rate(x[0], x[1], x[2], x[3], v[0], v[1], v[2], v[3]) > 0)) return false;
    for (int i = 0; i < 4; ++i)
        for (int j = i + 1; j < 4; ++j) {
            const real si = v[i].norm(), sj = v[j].norm();
            const real slow = std::min(si, sj), fast = std::max(si, sj);
            if (fast > splash_speed_ratio * slow) return true;
            if (slow > 0 && v[i].dot(v[j]) < splash_cosine * si * sj) return true;
        }
    return false;
}

namespace {

/// A moving node on the free surface, or flying: the nodes a splash is made of.
bool splash_node(model::Flags f) {
    return !model::is_fixed(f) && (f & (model::free_surface | model::isolated)) != 0;
}

} // namespace

void classify_tets(std::span<const Vec3> x, std::span<const model::Flags> flags,
                   const model::Solids& solids, const AlphaShapeParams& params, TetMesh& mesh,
                   std::vector<real>& scratch, const AdvectedDomain* advected,
                   std::span<const Vec3> v) {
    mesh.h = mean_shortest_edge(x, mesh, scratch);
    const bool last_mesh = advected != nullptr && !advected->empty();
    const bool by_domain = last_mesh && params.advected_alpha > 0;
    const bool by_edges = last_mesh && params.memory_alpha > 0;
    const bool splash = last_mesh && params.drop_splash && v.size() == x.size();
    const std::size_t n = mesh.tets.size();
    mesh.status.resize(n);
    scratch.resize(std::max(scratch.size(), n));
    std::span<real> volume(scratch.data(), n);

    // Pass 1: every criterion but the sliver one; sum the volumes of the survivors.
    struct Sum {
        real volume = 0;
        std::size_t kept = 0, advected = 0, remembered = 0, splash = 0;
    };
    // Deterministic: the same chunks summed in the same order in every run.
    const Sum total = tbb::parallel_deterministic_reduce(
        tbb::blocked_range<std::size_t>(0, n, 4096), Sum{},
        [&](const tbb::blocked_range<std::size_t>& r, Sum acc) {
            for (std::size_t e = r.begin(); e != r.end(); ++e) {
                const Tet& t = mesh.tets[e];
                const Vec3 &a = x[t[0]], &b = x[t[1]], &c = x[t[2]], &d = x[t[3]];
                volume[e] = signed_volume(a, b, c, d);
                const Vec3 centroid = 0.25 * (a + b + c + d);
                TetStatus s = TetStatus::kept;
                bool from_advected = false, from_edges = false;
                if (model::is_fixed(flags[t[0]]) && model::is_fixed(flags[t[1]]) &&
                    model::is_fixed(flags[t[2]]) && model::is_fixed(flags[t[3]])) {
                    s = TetStatus::fixed_only;
                } else if (const real R = circumradius(a, b, c, d);
                           too_large(R, params.alpha, mesh.h)) {
                    from_edges = by_edges && !too_large(R, params.memory_alpha, mesh.h) &&
                                 advected->has_all_contacts(t, flags);
                    from_advected = !from_edges && by_domain &&
                                    !too_large(R, params.advected_alpha, mesh.h) &&
                                    advected->contains(t, centroid);
                    if (!from_edges && !from_advected) s = TetStatus::too_large;
                }
                if (s == TetStatus::kept && splash && !from_edges &&
                    splash_node(flags[t[0]]) && splash_node(flags[t[1]]) &&
                    splash_node(flags[t[2]]) && splash_node(flags[t[3]]) &&
                    splash_velocities({a, b, c, d}, {v[t[0]], v[t[1]], v[t[2]], v[t[3]]}) &&
                    !advected->has_all_edges(t)) {
                    s = TetStatus::splash;
                    ++acc.splash;
                }
                if (s == TetStatus::kept && solids.contains(centroid)) s = TetStatus::in_solid;
                if (s == TetStatus::kept && from_advected) ++acc.advected;
                if (s == TetStatus::kept && from_edges) ++acc.remembered;
                mesh.status[e] = s;
                if (s == TetStatus::kept) {
                    acc.volume += volume[e];
                    ++acc.kept;
                }
            }
            return acc;
        },
        [](Sum l, Sum r) {
            return Sum{l.volume + r.volume, l.kept + r.kept, l.advected + r.advected,
                       l.remembered + r.remembered, l.splash + r.splash};
        });
    mesh.advected_kept = static_cast<index_t>(total.advected);
    mesh.remembered_kept = static_cast<index_t>(total.remembered);
    mesh.splash_dropped = static_cast<index_t>(total.splash);

    // Pass 2: slivers, against the mean volume of the survivors.
    const real threshold =
        total.kept > 0 ? params.sliver_fraction * total.volume / static_cast<real>(total.kept) : 0;
    mesh.kept.clear();
    for (std::size_t e = 0; e < n; ++e) {
        if (mesh.status[e] != TetStatus::kept) continue;
        if (volume[e] < threshold)
            mesh.status[e] = TetStatus::sliver;
        else
            mesh.kept.push_back(static_cast<index_t>(e));
    }
}

} // namespace frana::mesh
