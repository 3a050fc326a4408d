#include "sim/volume_ledger.hpp"

#include <stdexcept>

#include "model/flags.hpp"

namespace frana::sim {

namespace {

std::vector<real> copy(std::span<const real> v) {
    return {v.begin(), v.end()};
}

} // namespace

VolumeLedger::VolumeLedger(std::span<const real> kept, std::span<const real> flying)
    : solver_(kept.size(), 0.0), remesh_(kept.size(), 0.0), added_(kept.size(), 0.0),
      removed_(kept.size(), 0.0) {
    start_.resize(kept.size());
    for (std::size_t m = 0; m < kept.size(); ++m)
        start_[m] = kept[m] + (m < flying.size() ? flying[m] : 0);
    total_ = start_;
}

LedgerStep VolumeLedger::step(std::span<const real> remeshed, std::span<const real> moved,
                              std::span<const real> flying, std::span<const real> outflow) {
    const std::size_t n = start_.size();
    LedgerStep s{std::vector<real>(n), std::vector<real>(n), copy(flying)};
    for (std::size_t m = 0; m < n; ++m) {
        const real total = moved[m] + flying[m] + outflow[m];
        s.solver[m] = moved[m] - remeshed[m];
        // The rest of the change since the last step: not the kept volume's jump alone, since
        // particles that start or stop flying, or leave, move volume between the three parts.
        s.remesh[m] = total - total_[m] - s.solver[m];
        solver_[m] += s.solver[m];
        remesh_[m] += s.remesh[m];
        total_[m] = total;
    }
    return s;
}

void VolumeLedger::count_nodes(std::span<const index_t> added, std::span<const index_t> removed) {
    for (std::size_t m = 0; m < start_.size(); ++m) {
        if (m < added.size()) added_[m] += static_cast<real>(added[m]);
        if (m < removed.size()) removed_[m] += static_cast<real>(removed[m]);
    }
}

void VolumeLedger::close(std::span<const real> kept, std::span<const real> flying,
                         std::span<const real> outflow) {
    for (std::size_t m = 0; m < start_.size(); ++m) {
        const real total = kept[m] + flying[m] + outflow[m];
        remesh_[m] += total - total_[m];
        total_[m] = total;
    }
}

std::vector<real> VolumeLedger::values() const {
    std::vector<real> v;
    for (const auto* part : {&start_, &total_, &solver_, &remesh_, &added_, &removed_})
        v.insert(v.end(), part->begin(), part->end());
    return v;
}

VolumeLedger VolumeLedger::from_values(std::span<const real> values, index_t materials) {
    const auto n = static_cast<std::size_t>(materials);
    if (values.size() != 6 * n)
        throw std::invalid_argument("a volume ledger of 6 values per material");
    VolumeLedger l;
    std::size_t at = 0;
    for (auto* part : {&l.start_, &l.total_, &l.solver_, &l.remesh_, &l.added_, &l.removed_}) {
        part->assign(values.begin() + static_cast<std::ptrdiff_t>(at),
                     values.begin() + static_cast<std::ptrdiff_t>(at + n));
        at += n;
    }
    return l;
}

std::vector<real> flying_volume(const model::ParticleCloud& cloud, index_t materials) {
    std::vector<real> out(static_cast<std::size_t>(materials), 0.0);
    const auto mat = cloud.material();
    const auto volume = cloud.volume();
    for (index_t i = 0; i < cloud.size(); ++i)
        if (cloud.has(i, model::NodeFlag::isolated) && mat[i] >= 0 && mat[i] < materials)
            out[static_cast<std::size_t>(mat[i])] += volume[i];
    return out;
}

} // namespace frana::sim
