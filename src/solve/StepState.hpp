#pragma once
// What the phases of one step share (solve/FractionalStep.hpp): per equation, i.e. per active
// node of the step's mesh (fem::DofMap), its velocities and pressures through the Picard
// iterations and the kind of node it is. The phases read and write these arrays in place;
// each keeps its own work arrays. Vector fields are stored per component.
#include <array>
#include <vector>

#include "core/types.hpp"
#include "fem/DofMap.hpp"
#include "fem/P1Pattern.hpp"

namespace frana::solve {

using Field = std::vector<real>;
using Fields = std::array<Field, 3>;

struct StepState {
    real dt = 0;            ///< the step's time step
    fem::DofMap dofs;       ///< active nodes <-> equations
    fem::P1Pattern pattern; ///< the kept tets over the equations, TetOrder::by_equation

    Fields v_old;         ///< v^n (Eulerian nodes: transported; new nodes: carried)
    Fields v_iter;        ///< v^k, the Picard iterate
    Fields v_pred;        ///< v~, the momentum predictor's
    Fields v_new;         ///< the corrected velocity of the iteration
    Fields wall_velocity; ///< the velocity of the Dirichlet nodes
    Fields projection;    ///< pi, the nodal projection of grad p^n
    Field p;              ///< p^k
    Field p_old;          ///< p^n (0 in the non-incremental form)
    Field dp;             ///< the pressure increment of the iteration
    Field mass;           ///< lumped mass

    std::vector<char> fixed;        ///< never moves: a wall or basal node
    std::vector<char> dirichlet;    ///< velocity given: walls, no-slip basal nodes
    std::vector<char> free_surface; ///< on the free surface (mesh::update_node_state)

    [[nodiscard]] index_t size() const { return dofs.size(); }
    /// Resizes every array to n equations.
    void resize(index_t n) {
        const auto nn = static_cast<std::size_t>(n);
        for (Fields* f : {&v_old, &v_iter, &v_pred, &v_new, &wall_velocity, &projection})
            for (auto& c : *f) c.resize(nn);
        for (Field* f : {&p, &p_old, &dp, &mass}) f->resize(nn);
        fixed.resize(nn);
        dirichlet.resize(nn);
        free_surface.resize(nn);
    }
};

[[nodiscard]] inline Vec3 at(const Fields& f, index_t eq) {
    return {f[0][eq], f[1][eq], f[2][eq]};
}

} // namespace frana::solve
