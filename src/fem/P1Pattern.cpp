#include "fem/P1Pattern.hpp"

#include <algorithm>
#include <atomic>
#include <limits>
#include <stdexcept>

#include <tbb/enumerable_thread_specific.h>

namespace frana::fem {

void P1Pattern::build(const mesh::TetMesh& mesh, const DofMap& dofs, TetOrder order) {
    const index_t n = dofs.size();
    const index_t ntets = mesh.kept_count();
    const auto equations = [&](index_t kept) {
        std::array<index_t, 4> eqs;
        for (int a = 0; a < 4; ++a) eqs[a] = dofs.equation(mesh.kept_tet(kept)[a]);
        return eqs;
    };
    tet_equations_.resize(static_cast<std::size_t>(ntets));
    kept_.clear();
    if (order == TetOrder::by_equation) {
        // Counting sort of the kept tets by their lowest equation, stable.
        std::vector<index_t> lowest(static_cast<std::size_t>(ntets));
        tbb::parallel_for(tbb::blocked_range<index_t>(0, ntets, 4096), [&](const auto& r) {
            for (index_t k = r.begin(); k != r.end(); ++k) {
                const auto eqs = equations(k);
                lowest[k] = std::min(std::min(eqs[0], eqs[1]), std::min(eqs[2], eqs[3]));
            }
        });
        std::vector<index_t> start(static_cast<std::size_t>(n) + 1, 0);
        for (index_t k = 0; k < ntets; ++k) ++start[lowest[k] + 1];
        for (index_t i = 0; i < n; ++i) start[i + 1] += start[i];
        kept_.resize(static_cast<std::size_t>(ntets));
        for (index_t k = 0; k < ntets; ++k) kept_[start[lowest[k]]++] = k;
    }
    tbb::parallel_for(tbb::blocked_range<index_t>(0, ntets, 4096), [&](const auto& r) {
        for (index_t k = r.begin(); k != r.end(); ++k) tet_equations_[k] = equations(kept_index(k));
    });

    // Row -> (tet, local vertex), by counting sort: within a row, slots by increasing tet.
    row_tets_start_.assign(static_cast<std::size_t>(n) + 1, 0);
    for (const auto& t : tet_equations_)
        for (index_t eq : t) ++row_tets_start_[eq + 1];
    for (index_t i = 0; i < n; ++i) row_tets_start_[i + 1] += row_tets_start_[i];
    row_tets_.resize(4 * static_cast<std::size_t>(ntets));
    {
        std::vector<index_t> fill(row_tets_start_.begin(), row_tets_start_.end() - 1);
        for (index_t k = 0; k < ntets; ++k)
            for (int a = 0; a < 4; ++a) row_tets_[fill[tet_equations_[k][a]]++] = 4 * k + a;
    }

    // Columns of each row: the equations of the row's tets, sorted and unique. A row with T
    // slots has at most 3 T + 1 columns: they are collected at that bound's offset in
    // `scratch_`, then packed. `where` marks the columns met in the current row (-1 elsewhere,
    // restored after each row).
    tbb::enumerable_thread_specific<std::vector<index_t>> where_local(
        [n] { return std::vector<index_t>(static_cast<std::size_t>(n), invalid_index); });
    const auto bound = [&](index_t i) { return 3 * row_tets_start_[i] + i; };
    scratch_.resize(static_cast<std::size_t>(bound(n)));
    pattern_.rows = n;
    pattern_.row_start.resize(static_cast<std::size_t>(n) + 1);
    pattern_.row_start[0] = 0;
    slot_entry_.resize(row_tets_.size());
    std::atomic<bool> too_long{false};
    tbb::parallel_for(tbb::blocked_range<index_t>(0, n, 1024), [&](const auto& r) {
        auto& where = where_local.local();
        for (index_t i = r.begin(); i != r.end(); ++i) {
            const auto first = scratch_.begin() + bound(i);
            auto last = first;
            for (index_t s = row_tets_start_[i]; s < row_tets_start_[i + 1]; ++s)
                for (index_t eq : tet_equations_[row_tets_[s] / 4])
                    if (where[eq] == invalid_index) {
                        where[eq] = 0;
                        *last++ = eq;
                    }
            std::sort(first, last);
            const auto count = static_cast<index_t>(last - first);
            if (count > std::numeric_limits<std::uint16_t>::max()) too_long = true;
            for (auto it = first; it != last; ++it) where[*it] = static_cast<index_t>(it - first);
            // Each (tet, a) of row i writes only entries (a, *): rows own disjoint entries.
            for (index_t s = row_tets_start_[i]; s < row_tets_start_[i + 1]; ++s) {
                const auto& eqs = tet_equations_[row_tets_[s] / 4];
                for (int b = 0; b < 4; ++b)
                    slot_entry_[s][b] = static_cast<std::uint16_t>(where[eqs[b]]);
            }
            for (auto it = first; it != last; ++it) where[*it] = invalid_index;
            pattern_.row_start[i + 1] = count;
        }
    });
    if (too_long) throw std::length_error("P1Pattern: a row with more than 65535 entries");
    for (index_t i = 0; i < n; ++i) pattern_.row_start[i + 1] += pattern_.row_start[i];
    pattern_.column.resize(static_cast<std::size_t>(pattern_.row_start[n]));
    tbb::parallel_for(tbb::blocked_range<index_t>(0, n, 4096), [&](const auto& r) {
        for (index_t i = r.begin(); i != r.end(); ++i)
            std::copy_n(scratch_.begin() + bound(i),
                        pattern_.row_start[i + 1] - pattern_.row_start[i],
                        pattern_.column.begin() + pattern_.row_start[i]);
    });
    pattern_.value.clear(); // only the pattern is kept
}

void P1Pattern::adopt(CsrMatrix& A) const {
    if (A.rows != pattern_.rows || A.row_start != pattern_.row_start ||
        A.column != pattern_.column) {
        A.rows = pattern_.rows;
        A.row_start = pattern_.row_start;
        A.column = pattern_.column;
    }
    A.value.resize(pattern_.column.size());
}

void P1Pattern::shape(CsrMatrix& A) const {
    adopt(A);
    std::fill(A.value.begin(), A.value.end(), 0.0);
}

} // namespace frana::fem
