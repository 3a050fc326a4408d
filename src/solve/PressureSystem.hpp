#pragma once
// The pressure equation of the step (docs/design.md section 4), for the increment
// dp = p - p^n of the incremental scheme:
//   (1/rho + tau/dt) L dp = -D v~ / dt - (tau/dt) (L p^n - D_w pi) [+ the volume source]
// with L the P1 Laplacian, D the divergence of the mesh's velocity (Eulerian nodes at rest),
// tau the stabilisation and pi the nodal projection of grad p^n. Its known rows (the free
// surface, the pins: solve/PressureConstraints.hpp) are identities; the solve is for dp less
// their values, which are added back after it. Also the pressure of the first instant, which
// holds the fluid at rest against gravity.
#include <memory>
#include <string>
#include <vector>

#include "fem/CsrMatrix.hpp"
#include "mesh/TetMesh.hpp"
#include "model/Material.hpp"
#include "model/ParticleCloud.hpp"
#include "solve/EulerianNodes.hpp"
#include "solve/LinearSolver.hpp"
#include "solve/PressureConstraints.hpp"
#include "solve/StepState.hpp"
#include "solve/element_state.hpp"
#include "solve/volume_source.hpp"
#include "solve/weak_surface.hpp"

namespace frana::solve {

class PressureSystem {
public:
    /// With `weak_surface`, the free surface's condition is the weak one
    /// (solve/weak_surface.hpp): its rows are solved, with the faces' Robin term.
    PressureSystem(const std::string& solver, bool weak_surface);

    /// The free-surface faces of the step's mesh, for the weak condition (a no-op without it).
    void prepare_surface(const mesh::TetMesh& mesh, const model::ParticleCloud& cloud,
                         const StepState& state) {
        if (weak_) surface_.prepare(mesh, cloud, state);
    }

    /// Sizes the right-hand side for a step of n equations.
    void begin(index_t n) {
        rhs_.resize(static_cast<std::size_t>(n));
        lift_.resize(static_cast<std::size_t>(n));
    }
    /// The matrix (1/rho + tau/dt) L, for the rows pass to fill.
    [[nodiscard]] fem::CsrMatrix& matrix() { return matrix_; }
    /// Once row eq of the matrix is complete: the weak surface's term, the known rows'
    /// identities, and the part of the known values in the other rows and of the surface term
    /// at p^n (the lift), so that the preconditioner can be set up before the right-hand side
    /// exists.
    void finish_row(index_t eq, const PressureConstraints& constraints, const StepState& state,
                    const ElementStates& elements);
    /// The preconditioner: a new one at the first Picard iteration, updated at the later ones.
    void prepare(int iteration);
    /// The right-hand side from v~, p^n and the elements (zero on the known rows).
    void assemble_rhs(const StepState& state, const ElementStates& elements,
                      const EulerianNodes& eulerian, const VolumeSource& source,
                      const PressureConstraints& constraints, bool stabilised);
    /// Solves for state.dp (from 0 at the first iteration, else from the last iterate), then
    /// sets state.p = p^n + dp. Throws RuntimeFailure if the solve does not converge.
    SolveReport solve(StepState& state, const PressureConstraints& constraints, int iteration,
                      const SolveControls& controls);

    /// Sets the pressure of the active nodes to the one that holds the fluid at rest against
    /// gravity on `mesh`: L_rho p = integral grad N . g (the weak form, whose boundary term on
    /// the walls carries the wall's reaction), p = 0 on the free surface (strongly, or weakly
    /// with the weak surface). Uses state.dofs and
    /// state.pattern (built here).
    SolveReport hydrostatic(model::ParticleCloud& cloud, const mesh::TetMesh& mesh,
                            StepState& state, const model::MaterialTable& materials,
                            const Vec3& gravity, const SolveControls& controls);

private:
    struct NodeLoad {
        Vec3 v;  ///< predicted velocity (0 on Eulerian nodes)
        Vec3 pi; ///< projection of grad p^n
    };
    struct ElementLoad {
        real divergence = 0;    ///< -integral(div v~ - s) / (4 dt)
        real stabilisation = 0; ///< tau |V| / dt
        Vec3 gradient_jump;     ///< grad p^n - the mean projection over the vertices
    };

    std::unique_ptr<LinearSolver> solver_;
    bool weak_ = false;
    WeakSurface surface_;
    fem::CsrMatrix matrix_;
    Field rhs_;
    Field lift_; ///< the known rows' part of rhs_
    std::vector<NodeLoad> node_load_;
    std::vector<ElementLoad> load_;
    std::vector<fem::Mat4> mat_buffer_;
    std::vector<fem::Vec4> vec_buffer_;
};

/// After a solve: the active nodes carry its pressure, the others (isolated, unused wall
/// nodes) do not (NodeFlag::solved).
void mark_solved(model::ParticleCloud& cloud);

} // namespace frana::solve
