#include "sim/move_particles.hpp"

#include <utility>

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include "model/SlidingSurface.hpp"

namespace frana::sim {

MoveReport move_particles(model::ParticleCloud& cloud, const mesh::TetMesh& mesh,
                          const model::Solids& solids, real dt, const Vec3& gravity) {
    const std::vector<model::Wall>& walls = solids.walls();
    // Solids::push_out is const and keeps no state: nodes may be pushed out in parallel.
    using Pushed = std::pair<index_t, index_t>;
    const Pushed pushed = tbb::parallel_reduce(
        tbb::blocked_range<index_t>(0, cloud.size(), 2048), Pushed{0, 0},
        [&](const tbb::blocked_range<index_t>& r, Pushed count) {
            for (index_t node = r.begin(); node != r.end(); ++node) {
                const bool active = cloud.has(node, model::NodeFlag::active);
                if (cloud.is_fixed(node)) {
                    if ((cloud.has(node, model::NodeFlag::basal) ||
                         model::on_slip_wall(cloud, walls, node)) &&
                        !active)
                        cloud.velocity()[node].setZero();
                    continue;
                }
                if (!active) {
                    cloud.acceleration()[node] = gravity;
                    cloud.pressure_rate()[node] = 0;
                    cloud.velocity()[node] += dt * gravity;
                    cloud.pressure()[node] = 0;
                }
                cloud.position()[node] += dt * cloud.velocity()[node];
                const unsigned moved = solids.push_out(
                    cloud.position()[node], cloud.velocity()[node], 0.1 * mesh.h, 0.5 * mesh.h);
                if (moved & model::pushed_out_of_wall) ++count.first;
                if (moved & model::pushed_out_of_surface) ++count.second;
            }
            return count;
        },
        [](Pushed a, Pushed b) {
            return Pushed{a.first + b.first, a.second + b.second};
        });
    return {pushed.first, pushed.second};
}

} // namespace frana::sim
