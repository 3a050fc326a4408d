#include "common/tank_driver.hpp"

#include <utility>

#include "mesh/boundary.hpp"
#include "model/seeding.hpp"
#include "sim/move_particles.hpp"
#include "solve/FractionalStep.hpp"

namespace frana::test {

namespace {

mesh::MesherParams mesher_params(const model::NumericsSpec& numerics) {
    mesh::MesherParams p;
    p.spacing = numerics.spacing;
    p.alpha_shape.alpha = numerics.alpha;
    return p;
}

} // namespace

TankDriver::TankDriver(model::CaseSpec spec, real dt, bool incremental)
    : spec_(std::move(spec)), cloud_(model::seed_particles(spec_)),
      solids_(model::case_solids(spec_)), mesher_(mesher_params(spec_.numerics)), dt_(dt) {
    solve::FractionalStepParams params;
    params.dt = dt;
    params.incremental = incremental;
    params.gravity = spec_.gravity;
    params.weak_free_surface = spec_.numerics.free_surface == "weak";
    scheme_ = std::make_unique<solve::FractionalStep>(params, spec_.materials, spec_.walls);
    start_volume_ = mesh::kept_volume_by_material(mesher_.remesh(cloud_, solids_), cloud_,
                                                  spec_.materials.size());
}

TankDriver::~TankDriver() = default;

void TankDriver::initial_pressure() {
    scheme_->initial_pressure(cloud_, mesher_.mesh());
}

void TankDriver::run(int steps, const std::function<void(int)>& after_step) {
    for (int s = 0; s < steps; ++s) {
        const auto& mesh = mesher_.remesh(cloud_, solids_);
        scheme_->advance(cloud_, mesh, {dt_, {}});
        sim::move_particles(cloud_, mesh, solids_, dt_, spec_.gravity);
        if (after_step) after_step(s);
    }
}

std::vector<real> TankDriver::kept_volume() {
    return mesh::kept_volume_by_material(mesher_.remesh(cloud_, solids_), cloud_,
                                         spec_.materials.size());
}

} // namespace frana::test
