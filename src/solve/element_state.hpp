#pragma once
// Per element of the step's mesh, what a Picard iteration computes from the iterate before it
// assembles (docs/design.md section 4): the geometry at the iteration's positions
// x^n + dt v^k (the mesh moved inside the iteration, seed 4.58-4.59), the element viscosity
// from the rheologies at the iterate's strain rate and pressure, the stabilisation tau of the
// incremental pressure, the velocity gradient whose off-diagonal part is the lagged viscous
// coupling, and grad p^n.
#include <array>
#include <vector>

#include "core/types.hpp"
#include "fem/tet_kernels.hpp"
#include "mesh/TetMesh.hpp"
#include "model/Material.hpp"
#include "model/ParticleCloud.hpp"
#include "solve/StepState.hpp"

namespace frana::solve {

/// Per-tet state of a Picard iteration.
struct TetState {
    fem::TetGeometry geometry; ///< at the iteration's positions
    real rho = 0;              ///< element density
    real mu = 0;               ///< element viscosity
    real tau = 0;              ///< pressure stabilisation
    real d2 = 0;               ///< d:d of the strain rate
    real p = 0;                ///< mean pressure of the vertices
};

/// Per-tet terms of the right-hand sides.
struct TetLoads {
    fem::Mat3 coupling_gradient; ///< grad v^k without its diagonal (lagged coupling)
    Vec3 grad_p_old;             ///< grad p^n
    Vec3 gradient_diagonal;      ///< the diagonal of grad v^k (convective term)
    real p_old_sum = 0;          ///< sum of p^n over the vertices
};

/// The density of an element: the mean over its moving nodes (docs/design.md section 4).
[[nodiscard]] real element_density(const model::ParticleCloud& cloud, const Tet& t,
                                   const model::MaterialTable& materials);

struct ElementParams {
    real regularisation = 1000; ///< N of the rheologies, s
    real stabilisation = 0;     ///< c of tau; 0: no stabilisation
};

/// The elements of the step, in the pattern's tet order.
class ElementStates {
public:
    /// Per tet, once per step: its vertices' materials (-1 for a fixed vertex), density and
    /// sum of p^n.
    void prepare(const model::ParticleCloud& cloud, const mesh::TetMesh& mesh,
                 const StepState& state, const model::MaterialTable& materials);
    /// Per tet, once per iteration, from the iterate of `state` and the positions x^n of the
    /// cloud.
    void update(const model::ParticleCloud& cloud, const StepState& state,
                const model::MaterialTable& materials, const ElementParams& params);

    [[nodiscard]] index_t size() const { return static_cast<index_t>(tet_.size()); }
    [[nodiscard]] const TetState& tet(index_t k) const { return tet_[k]; }
    [[nodiscard]] const TetLoads& loads(index_t k) const { return loads_[k]; }
    /// The materials of tet k's vertices, -1 for a fixed vertex.
    [[nodiscard]] const std::array<index_t, 4>& materials(index_t k) const { return material_[k]; }

private:
    /// Per equation, what the element pass reads of the tet's vertices, side by side.
    struct alignas(64) NodeState {
        Vec3 x;         ///< position of the iteration, x^n + dt v^k
        Vec3 v;         ///< v^k
        real p = 0;     ///< p^k
        real p_old = 0; ///< p^n
    };
    std::vector<NodeState> node_;
    std::vector<std::array<index_t, 4>> material_;
    std::vector<TetState> tet_;
    std::vector<TetLoads> loads_;
};

} // namespace frana::solve
