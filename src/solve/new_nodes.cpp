#include "solve/new_nodes.hpp"

#include <functional>

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include "core/parallel.hpp"

namespace frana::solve {

void NewNodes::carry_state(const model::ParticleCloud& cloud, StepState& state,
                           const EulerianNodes& eulerian) {
    const index_t n = state.size();
    const fem::P1Pattern& pattern = state.pattern;
    known_.resize(static_cast<std::size_t>(n));
    const index_t unknown_at_start = tbb::parallel_reduce(
        tbb::blocked_range<index_t>(0, n, 4096), index_t{0},
        [&](const tbb::blocked_range<index_t>& r, index_t u) {
            for (index_t eq = r.begin(); eq != r.end(); ++eq) {
                known_[eq] = cloud.has(state.dofs.node(eq), model::NodeFlag::solved);
                u += known_[eq] ? 0 : 1;
            }
            return u;
        },
        std::plus<>());
    sum_.resize(known_.size());
    count_.resize(known_.size());
    for (auto& c : velocity_) c.resize(known_.size());
    index_t unknown = unknown_at_start;
    for (int sweep = 0; sweep < 4 && unknown > 0; ++sweep) {
        // Sums over the known neighbours, each counted once per tet they share with the node.
        parallel_for(n, [&](index_t eq) {
            sum_[eq] = 0;
            count_[eq] = 0;
            for (auto& c : velocity_) c[eq] = 0;
            if (known_[eq]) return;
            for (index_t slot : pattern.row_slots(eq))
                for (index_t other : pattern.tet_equations(slot / 4))
                    if (known_[other]) {
                        sum_[eq] += state.p[other];
                        for (int i = 0; i < 3; ++i) velocity_[i][eq] += state.v_old[i][other];
                        ++count_[eq];
                    }
        });
        unknown = tbb::parallel_reduce(
            tbb::blocked_range<index_t>(0, n, 4096), index_t{0},
            [&](const tbb::blocked_range<index_t>& r, index_t u) {
                for (index_t eq = r.begin(); eq != r.end(); ++eq) {
                    if (known_[eq]) continue;
                    if (count_[eq] > 0) {
                        state.p[eq] = sum_[eq] / count_[eq];
                        known_[eq] = 1;
                        if (const index_t b = eulerian.slot(eq); b != invalid_index) {
                            Vec3 v = at(velocity_, eq);
                            v /= count_[eq];
                            v -= eulerian.node(b).held * v;
                            for (int i = 0; i < 3; ++i)
                                state.v_old[i][eq] = state.v_iter[i][eq] = v[i];
                        }
                    } else {
                        ++u;
                    }
                }
                return u;
            },
            std::plus<>());
    }
}

} // namespace frana::solve
