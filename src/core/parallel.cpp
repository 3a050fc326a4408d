#include "core/parallel.hpp"

#include <tbb/global_control.h>
#include <tbb/info.h>

namespace frana {

// The control is constructed in place: a global_control that is copied or moved from a
// temporary is not registered with TBB, and the temporary's destructor lifts the limit.
struct ThreadLimit::Impl {
    explicit Impl(std::size_t threads)
        : control(tbb::global_control::max_allowed_parallelism, threads) {}
    tbb::global_control control;
};

ThreadLimit::ThreadLimit(int threads)
    : impl_(std::make_unique<Impl>(
          static_cast<std::size_t>(threads > 0 ? threads : tbb::info::default_concurrency()))),
      threads_(threads > 0 ? threads : tbb::info::default_concurrency()) {}

ThreadLimit::~ThreadLimit() = default;

int active_threads() {
    return static_cast<int>(
        tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
}

} // namespace frana
