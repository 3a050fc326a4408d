#include "fem/dirichlet.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace frana::fem {

void apply_dirichlet(CsrMatrix& A, std::span<real> b, std::span<const char> fixed,
                     std::span<const real> value) {
    tbb::parallel_for(tbb::blocked_range<index_t>(0, A.rows, 2048), [&](const auto& r) {
        for (index_t i = r.begin(); i != r.end(); ++i) apply_dirichlet_row(A, i, b, fixed, value);
    });
}

} // namespace frana::fem
