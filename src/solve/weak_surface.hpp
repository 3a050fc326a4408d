#pragma once
// The weak free-surface condition of the pressure equation (docs/solver.md, "The weak free
// surface"; numerics.free_surface = "weak"). In place of the strong p = 0 row, a free-surface
// node keeps its continuity row, and the faces of the free surface carry a Robin term: the
// pressure falls to zero across a layer delta = h/2 beyond the surface nodes, the half spacing
// of fluid that each surface particle stands for,
//
//   dp/dn = -p / delta   on the free surface,
//
// which in the weak form of the pressure equation adds, for each free-surface face f of the
// kept tet e,
//
//   c_e / delta  integral_f N_i N_j dGamma  (p^n + dp)_j,      c_e = 1/rho_e + tau_e/dt,
//
// the coefficient of the element's Laplacian, so that the layer has the element's own
// operator. A sheet one or two particles thick, whose nodes are all on its surface, then still
// conserves its volume; with the strong rows nothing held it. Basal and wall nodes on the free
// surface (at a contact line) keep their rows in the same way.
#include <span>
#include <vector>

#include "fem/CsrMatrix.hpp"
#include "mesh/TetMesh.hpp"
#include "model/ParticleCloud.hpp"
#include "solve/StepState.hpp"

namespace frana::solve {

class WeakSurface {
public:
    /// The free-surface faces of `mesh` at the cloud's positions, on the equations of `state`
    /// (its dofs), with delta = h/2 for the mesh size h.
    void prepare(const mesh::TetMesh& mesh, const model::ParticleCloud& cloud,
                 const StepState& state);

    /// The faces' term in row eq of A with the coefficient coefficient(k) of the face's tet k
    /// (the pattern's order):
    /// adds it to the row's entries and returns its product with `p` (the row's part of the
    /// term at the pressure p, for the right-hand side of the increment).
    template <typename Coefficient>
    real add_row(fem::CsrMatrix& A, index_t eq, std::span<const real> p,
                 Coefficient coefficient) const {
        real product = 0;
        for (index_t at = row_start_[eq]; at < row_start_[eq + 1]; ++at) {
            const Face& f = faces_[row_faces_[at]];
            const real c = coefficient(f.element) * f.area / (12 * delta_);
            for (int b = 0; b < 3; ++b) {
                const real m = (f.eq[b] == eq ? 2 : 1) * c;
                A.value[A.find(eq, f.eq[b])] += m;
                product += m * p[f.eq[b]];
            }
        }
        return product;
    }

    /// True if row eq is on a face of the free surface.
    [[nodiscard]] bool on_surface(index_t eq) const { return row_start_[eq + 1] > row_start_[eq]; }
    [[nodiscard]] index_t faces() const { return static_cast<index_t>(faces_.size()); }
    [[nodiscard]] real delta() const { return delta_; }

private:
    struct Face {
        std::array<index_t, 3> eq;
        real area;
        index_t element; ///< its tet, in the order of the step's pattern (and elements)
    };
    std::vector<Face> faces_;
    std::vector<index_t> row_start_; ///< per equation, its faces in row_faces_
    std::vector<index_t> row_faces_;
    std::vector<index_t> element_of_kept_;
    real delta_ = 0;
};

} // namespace frana::solve
