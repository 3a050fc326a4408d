#pragma once
// A square sparse matrix in compressed sparse row form, with the sparsity pattern of P1
// tetrahedra: row i holds the nodes that share a kept tet with node i. The pattern is built
// once per remesh and reused for every operator and Picard iteration of the step.
#include <span>
#include <vector>

#include <Eigen/SparseCore>

#include "core/types.hpp"

namespace frana::fem {

struct CsrMatrix {
    index_t rows = 0;
    /// Unknowns per node: 1 for a scalar field, 3 for a velocity stored node-major (rows
    /// 3 a .. 3 a + 2 are the components of node a). Preconditioners may treat the diagonal
    /// blocks of that size as one (block Jacobi, systems AMG).
    index_t block_size = 1;
    std::vector<index_t> row_start; ///< size rows + 1
    std::vector<index_t> column;    ///< sorted within each row
    std::vector<real> value;

    [[nodiscard]] index_t nonzeros() const { return static_cast<index_t>(column.size()); }
    /// Position of entry (i, j) in `value`, or invalid_index if it is not in the pattern.
    [[nodiscard]] index_t find(index_t i, index_t j) const;
    /// y = A x.
    void multiply(std::span<const real> x, std::span<real> y) const;
    /// A read-only Eigen view (no copy).
    [[nodiscard]] Eigen::Map<const Eigen::SparseMatrix<real, Eigen::RowMajor, index_t>>
    eigen() const {
        return {rows, rows, nonzeros(), row_start.data(), column.data(), value.data()};
    }
};

} // namespace frana::fem
