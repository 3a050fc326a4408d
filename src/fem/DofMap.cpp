#include "fem/DofMap.hpp"

#include <atomic>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace frana::fem {

void DofMap::assign(const mesh::TetMesh& mesh, index_t node_count) {
    equation_.assign(static_cast<std::size_t>(node_count), invalid_index);
    // Mark the nodes of the kept tets (several tets may mark a node at once: atomic stores).
    tbb::parallel_for(tbb::blocked_range<index_t>(0, mesh.kept_count(), 8192), [&](const auto& r) {
        for (index_t k = r.begin(); k != r.end(); ++k)
            for (index_t v : mesh.kept_tet(k))
                std::atomic_ref<index_t>(equation_[v]).store(0, std::memory_order_relaxed);
    });
    node_.clear();
    for (index_t i = 0; i < node_count; ++i)
        if (equation_[i] == 0) {
            equation_[i] = static_cast<index_t>(node_.size());
            node_.push_back(i);
        }
}

} // namespace frana::fem
