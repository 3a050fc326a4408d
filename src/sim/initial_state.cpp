#include "sim/initial_state.hpp"

#include "core/Stopwatch.hpp"
#include "io/case_toml.hpp"
#include "model/seeding.hpp"

namespace frana::sim {

InitialState build_initial_state(model::CaseSpec spec, int threads) {
    Stopwatch clock;
    model::ParticleCloud cloud = model::seed_particles(spec);
    const double seeding = clock.seconds();
    model::Solids solids = model::case_solids(spec);
    mesh::Mesher mesher(mesh::mesher_params(spec.numerics, threads));
    mesher.remesh(cloud, solids);
    return {std::move(spec), std::move(cloud), std::move(solids), std::move(mesher), seeding};
}

InitialState build_initial_state(const std::filesystem::path& case_file, int threads) {
    return build_initial_state(io::load_case(case_file), threads);
}

std::vector<real> block_volume_by_material(const model::CaseSpec& spec) {
    std::vector<real> v(static_cast<std::size_t>(spec.materials.size()), 0.0);
    for (const auto& b : spec.blocks) v[b.material] += model::volume(b.shape);
    return v;
}

} // namespace frana::sim
