#pragma once
// The choice between CGAL's parallel and sequential insertion for a tessellation with threads > 1
// (mesh/delaunay.cpp), from the times of the calls so far. No CGAL here, so that it is tested
// on its own.
#include <algorithm>
#include <cstddef>

namespace frana::mesh {

/// Which insertion a tessellation with threads > 1 uses. CGAL's parallel insertion spins on its
/// lock grid: on a machine where another process holds a core, the thread that holds a lock is
/// descheduled and the others spin, and the 2-thread insertion was 2.7 times slower than the
/// 1-thread one (the dam break beside one busy process). Both insertions give the same tets
/// (the tessellation is unique and canonical_order fixes their order), so the choice changes no
/// result. Each call takes the faster by its recent time per point; now and then a call times
/// the other, so that the choice follows the machine's load. The gap between such probes starts
/// at `first_gap` calls and doubles, up to `last_gap`, each time the probe confirms the choice,
/// so that on a steady machine the probes cost well under 1 % of the insertions.
class InsertionChoice {
public:
    static constexpr long first_gap = 8;
    static constexpr long last_gap = 512;
    static constexpr double weight = 0.5; ///< of the newest time in each running mean

    /// True if this call is to take the parallel insertion.
    [[nodiscard]] bool parallel() {
        ++calls_;
        // The first call pays for fresh memory (TetMesh, the triangulation) and is not timed;
        // the next two time each insertion once.
        if (calls_ <= 2) return true;
        if (calls_ == 3) return false;
        probing_ = calls_ >= next_probe_;
        return probing_ ? !faster_parallel() : faster_parallel();
    }
    void record(bool parallel, double seconds, std::size_t points) {
        if (calls_ == 1 || points == 0) return;
        sequential_calls_ += parallel ? 0 : 1;
        const bool before = faster_parallel();
        double& mean = parallel ? par_ : seq_;
        const double per_point = seconds / static_cast<double>(points);
        // A probe times an insertion whose mean is old (the load may have changed since): it
        // replaces the mean.
        mean = mean < 0 || probing_ ? per_point : weight * per_point + (1 - weight) * mean;
        if (calls_ == 3) next_probe_ = calls_ + gap_;
        if (!probing_) return;
        // A probe that changes the choice starts the gaps again; one that confirms it doubles.
        gap_ = faster_parallel() == before ? std::min(2 * gap_, last_gap) : first_gap;
        next_probe_ = calls_ + gap_;
        probing_ = false;
    }
    [[nodiscard]] long sequential_calls() const { return sequential_calls_; }

private:
    [[nodiscard]] bool faster_parallel() const { return par_ <= seq_; }
    long calls_ = 0, sequential_calls_ = 0;
    long gap_ = first_gap, next_probe_ = 0;
    bool probing_ = false;
    double par_ = -1, seq_ = -1; ///< running mean seconds per point (-1: not timed yet)
};

} // namespace frana::mesh
