#pragma once
// Dirichlet conditions by symmetric elimination: a fixed row becomes the identity, and its
// known value moves to the right-hand side of the free rows. The matrix stays symmetric
// positive definite, so CG, Cholesky and AMG apply unchanged.
#include <span>

#include "fem/CsrMatrix.hpp"

namespace frana::fem {

/// For every equation i with fixed[i] != 0: x_i = value[i]. Modifies A and b in place.
void apply_dirichlet(CsrMatrix& A, std::span<real> b, std::span<const char> fixed,
                     std::span<const real> value);

/// apply_dirichlet restricted to row i: changes row i of A and b[i] only (reads value[j] of
/// the fixed columns j), so rows may be done in any order, in parallel.
inline void apply_dirichlet_row(CsrMatrix& A, index_t i, std::span<real> b,
                                std::span<const char> fixed, std::span<const real> value) {
    if (fixed[i]) {
        for (index_t k = A.row_start[i]; k < A.row_start[i + 1]; ++k)
            A.value[k] = A.column[k] == i ? 1.0 : 0.0;
        b[i] = value[i];
        return;
    }
    for (index_t k = A.row_start[i]; k < A.row_start[i + 1]; ++k)
        if (fixed[A.column[k]]) {
            b[i] -= A.value[k] * value[A.column[k]];
            A.value[k] = 0.0;
        }
}

} // namespace frana::fem
