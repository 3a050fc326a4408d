#pragma once
// Thread control: one place decides how many worker threads TBB may use.
#include <memory>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "core/types.hpp"

namespace frana {

/// Limits TBB to `threads` workers for the lifetime of the object (0 = all cores).
class ThreadLimit {
public:
    explicit ThreadLimit(int threads);
    ~ThreadLimit();
    ThreadLimit(const ThreadLimit&) = delete;
    ThreadLimit& operator=(const ThreadLimit&) = delete;
    /// The number of threads in force.
    [[nodiscard]] int threads() const { return threads_; }

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
    int threads_;
};

/// Threads TBB would use now.
int active_threads();

/// f(i) for i in [0, n) on the TBB workers, in chunks of at least `grain`: for loops whose
/// iterations write only their own entries.
template <typename F>
void parallel_for(index_t n, F&& f, index_t grain = 1024) {
    tbb::parallel_for(tbb::blocked_range<index_t>(0, n, grain),
                      [&](const tbb::blocked_range<index_t>& r) {
                          for (index_t i = r.begin(); i != r.end(); ++i) f(i);
                      });
}

} // namespace frana
