#pragma once
// Fluid at rest in a tank, run by the solver itself rather than by the driver of `frana run`:
// the case's particles seeded, meshed, the pressure that holds them at rest solved, then steps
// of the fractional-step scheme, each on a fresh mesh of the cloud. The verification tests of
// hydrostatics (test_hydrostatic_tank, test_two_fluid_hydrostatics) build their tanks with
// CaseBuilder and run them here.
//
// Every call into the solver's API (solve::FractionalStep) is in tank_driver.cpp.
#include <functional>
#include <memory>
#include <vector>

#include "mesh/Mesher.hpp"
#include "model/CaseSpec.hpp"
#include "model/ParticleCloud.hpp"
#include "model/Wall.hpp"

namespace frana::solve {
class FractionalStep;
}

namespace frana::test {

class TankDriver {
public:
    /// Seeds `spec`'s particles and makes the first mesh (spec.numerics' spacing and alpha, the
    /// mesher's defaults otherwise); the scheme (its defaults otherwise) takes steps of `dt`
    /// under spec.gravity, in its incremental form or not.
    TankDriver(model::CaseSpec spec, real dt, bool incremental = true);
    ~TankDriver();
    TankDriver(const TankDriver&) = delete;
    TankDriver& operator=(const TankDriver&) = delete;

    /// Solves the pressure that holds the fluid at rest on the first mesh, as `frana run`
    /// starts: call it once, before the first step.
    void initial_pressure();
    /// Takes `steps` steps, remeshing the cloud before each; calls `after_step(s)` after step s.
    void run(int steps, const std::function<void(int)>& after_step = {});
    /// Remeshes the cloud and returns each material's kept volume on that mesh.
    [[nodiscard]] std::vector<real> kept_volume();

    /// Each material's kept volume on the first mesh.
    [[nodiscard]] const std::vector<real>& start_volume() const { return start_volume_; }
    [[nodiscard]] const model::ParticleCloud& cloud() const { return cloud_; }
    [[nodiscard]] const model::CaseSpec& spec() const { return spec_; }
    [[nodiscard]] real dt() const { return dt_; }

private:
    model::CaseSpec spec_;
    model::ParticleCloud cloud_;
    model::Solids solids_;
    mesh::Mesher mesher_;
    real dt_;
    std::unique_ptr<solve::FractionalStep> scheme_;
    std::vector<real> start_volume_;
};

} // namespace frana::test
