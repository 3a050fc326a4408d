#pragma once
// Assembly of P1 tetrahedral operators into CSR. The pattern and, for every (kept tet, local
// vertex) pair, the positions of its four local entries in the CSR values are built once per
// remesh. Every assembly sums row by row (parallel over rows: each thread owns its rows, so no
// atomics and a fixed summation order, which makes the result independent of the thread count).
//
// Two ways to assemble:
// - assemble_matrix / assemble_vector take whole element matrices (vectors), computed once per
//   tet into a buffer before the row sums;
// - assemble_rows / gather_rows take row a of the element matrices (vectors) of tet k,
//   computed inside the row sums from per-tet data, for any number of operators at once: no
//   buffer, one pass for all of them.
// Tet indices k are those of the pattern: the order of mesh.kept, or with
// TetOrder::by_equation the kept tets sorted by their lowest equation (kept_index(k) maps back),
// so that the tets of neighbouring rows are neighbours in memory.
#include <algorithm>
#include <array>
#include <cstdint>
#include <span>
#include <type_traits>
#include <vector>

#include <Eigen/Core>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "core/types.hpp"
#include "fem/CsrMatrix.hpp"
#include "fem/DofMap.hpp"
#include "mesh/TetMesh.hpp"

namespace frana::fem {

using Mat4 = Eigen::Matrix<real, 4, 4>;
using Vec4 = Eigen::Matrix<real, 4, 1>;

class P1Pattern {
public:
    enum class TetOrder {
        kept,        ///< tet k is mesh.kept_tet(k)
        by_equation, ///< kept tets sorted by their lowest equation (stable)
    };

    /// Builds the pattern of the kept tets of `mesh` over the unknowns of `dofs`.
    void build(const mesh::TetMesh& mesh, const DofMap& dofs, TetOrder order = TetOrder::kept);

    [[nodiscard]] index_t rows() const { return pattern_.rows; }
    [[nodiscard]] index_t nonzeros() const { return pattern_.nonzeros(); }
    [[nodiscard]] index_t tets() const { return static_cast<index_t>(tet_equations_.size()); }
    /// Equations of the four vertices of tet k (in the vertex order of the mesh's tet).
    [[nodiscard]] const std::array<index_t, 4>& tet_equations(index_t k) const {
        return tet_equations_[k];
    }
    /// The (tet, local vertex) pairs at row i, as 4 k + a, by increasing k.
    [[nodiscard]] std::span<const index_t> row_slots(index_t i) const {
        return {row_tets_.data() + row_tets_start_[i],
                static_cast<std::size_t>(row_tets_start_[i + 1] - row_tets_start_[i])};
    }
    /// Index into mesh.kept of tet k.
    [[nodiscard]] index_t kept_index(index_t k) const { return kept_.empty() ? k : kept_[k]; }
    /// A matrix with this pattern and zero values (reuses A's memory; copies the pattern only
    /// if A does not have it already).
    void shape(CsrMatrix& A) const;

    /// A = sum over tets k of element(k) (a Mat4), placed at the tet's equations.
    /// `buffer` holds the element matrices between the two passes and is reused.
    template <typename Element>
    void assemble_matrix(CsrMatrix& A, Element&& element, std::vector<Mat4>& buffer) const;

    /// b = sum over tets k of element(k) (a Vec4). b must have rows() entries.
    template <typename Element>
    void assemble_vector(std::span<real> b, Element&& element, std::vector<Vec4>& buffer) const;

    /// What assemble_rows takes from one (tet k, local vertex a): column b of `matrix` holds
    /// entry (a, b) of the element matrix of each of the C matrices, `sums` the entries a of
    /// element vectors, of a type with `Sums::Zero()` and `+=` (a fixed-size Eigen vector, or a
    /// struct that names its entries).
    template <int C, typename Sums>
    struct RowTerms {
        Eigen::Matrix<real, C, 4> matrix;
        Sums sums;
    };

    /// In one pass over the rows, the C matrices A[c] (given this pattern here if needed) = sum
    /// over tets of their element matrices, and the row sums of element vectors: row(k, a)
    /// returns the RowTerms<C, Sums> of tet k at its vertex a. Once row i of every A[c] is
    /// complete, finish(i, sums) runs with the sums of row i, on the thread that owns row i: it
    /// may change row i of the A[c] and entry i of vectors (apply_dirichlet_row).
    template <int C, typename Sums, typename Row, typename Finish>
    void assemble_rows(const std::array<CsrMatrix*, C>& A, Row&& row, Finish&& finish) const;

    /// For every row i: finish(i, s) with s the sum over the (tet k, local vertex a) at row i
    /// of contribution(k, a), a fixed-size Eigen column vector (one entry per assembled
    /// vector), in a fixed order. finish runs on the thread that owns row i.
    template <typename Contribution, typename Finish>
    void gather_rows(Contribution&& contribution, Finish&& finish) const;

private:
    /// A takes this pattern (copied only if A does not have it); its values are left as they
    /// are, resized.
    void adopt(CsrMatrix& A) const;

    CsrMatrix pattern_;
    std::vector<std::array<index_t, 4>> tet_equations_;
    std::vector<index_t> kept_;           ///< pattern order -> kept index (empty: identity)
    std::vector<index_t> row_tets_start_; ///< CSR of the slots (kept tet, local vertex) by row
    std::vector<index_t> row_tets_;       ///< slot s: 4 k + a
    /// Slot s = (k, a) of row i: value position of local entry (a, b) minus row_start[i].
    std::vector<std::array<std::uint16_t, 4>> slot_entry_;
    std::vector<index_t> scratch_; ///< columns of the rows before packing (build)
    /// Rows per task of the parallel row loops.
    static constexpr index_t grain = 512;
};

template <typename Element>
void P1Pattern::assemble_matrix(CsrMatrix& A, Element&& element, std::vector<Mat4>& buffer) const {
    const index_t n = tets();
    buffer.resize(static_cast<std::size_t>(n));
    tbb::parallel_for(tbb::blocked_range<index_t>(0, n, 1024),
                      [&](const tbb::blocked_range<index_t>& r) {
                          for (index_t k = r.begin(); k != r.end(); ++k) buffer[k] = element(k);
                      });
    shape(A);
    tbb::parallel_for(
        tbb::blocked_range<index_t>(0, rows(), grain), [&](const tbb::blocked_range<index_t>& r) {
            for (index_t i = r.begin(); i != r.end(); ++i) {
                real* const value = A.value.data() + A.row_start[i];
                for (index_t s = row_tets_start_[i]; s < row_tets_start_[i + 1]; ++s) {
                    const index_t k = row_tets_[s] / 4, a = row_tets_[s] % 4;
                    for (int b = 0; b < 4; ++b) value[slot_entry_[s][b]] += buffer[k](a, b);
                }
            }
        });
}

template <typename Element>
void P1Pattern::assemble_vector(std::span<real> b, Element&& element,
                                std::vector<Vec4>& buffer) const {
    const index_t n = tets();
    buffer.resize(static_cast<std::size_t>(n));
    tbb::parallel_for(tbb::blocked_range<index_t>(0, n, 1024),
                      [&](const tbb::blocked_range<index_t>& r) {
                          for (index_t k = r.begin(); k != r.end(); ++k) buffer[k] = element(k);
                      });
    tbb::parallel_for(tbb::blocked_range<index_t>(0, rows(), grain),
                      [&](const tbb::blocked_range<index_t>& r) {
                          for (index_t i = r.begin(); i != r.end(); ++i) {
                              real s = 0;
                              for (index_t t = row_tets_start_[i]; t < row_tets_start_[i + 1]; ++t)
                                  s += buffer[row_tets_[t] / 4](row_tets_[t] % 4);
                              b[i] = s;
                          }
                      });
}

template <int C, typename Sums, typename Row, typename Finish>
void P1Pattern::assemble_rows(const std::array<CsrMatrix*, C>& A, Row&& row,
                              Finish&& finish) const {
    for (CsrMatrix* m : A) adopt(*m);
    using Entry = Eigen::Matrix<real, C, 1>;
    tbb::parallel_for(
        tbb::blocked_range<index_t>(0, rows(), grain), [&](const tbb::blocked_range<index_t>& r) {
            // Row i is summed in `sum`, entry by entry the C values side by side, then copied
            // out to the C matrices.
            std::vector<Entry> sum;
            for (index_t i = r.begin(); i != r.end(); ++i) {
                const index_t start = pattern_.row_start[i];
                const auto length = static_cast<std::size_t>(pattern_.row_start[i + 1] - start);
                sum.assign(length, Entry::Zero());
                Sums sums = Sums::Zero();
                for (index_t s = row_tets_start_[i]; s < row_tets_start_[i + 1]; ++s) {
                    const RowTerms<C, Sums> t = row(row_tets_[s] / 4, row_tets_[s] % 4);
                    for (int b = 0; b < 4; ++b) sum[slot_entry_[s][b]] += t.matrix.col(b);
                    sums += t.sums;
                }
                for (int c = 0; c < C; ++c) {
                    real* const value = A[c]->value.data() + start;
                    for (std::size_t e = 0; e < length; ++e) value[e] = sum[e][c];
                }
                finish(i, sums);
            }
        });
}

template <typename Contribution, typename Finish>
void P1Pattern::gather_rows(Contribution&& contribution, Finish&& finish) const {
    using Sum = std::decay_t<decltype(contribution(index_t{0}, index_t{0}))>;
    tbb::parallel_for(tbb::blocked_range<index_t>(0, rows(), grain),
                      [&](const tbb::blocked_range<index_t>& r) {
                          for (index_t i = r.begin(); i != r.end(); ++i) {
                              Sum sum = Sum::Zero();
                              for (index_t s = row_tets_start_[i]; s < row_tets_start_[i + 1]; ++s)
                                  sum += contribution(row_tets_[s] / 4, row_tets_[s] % 4);
                              finish(i, sum);
                          }
                      });
}

} // namespace frana::fem
