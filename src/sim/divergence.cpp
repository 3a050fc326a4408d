#include "sim/divergence.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace frana::sim {

real speed_limit(const model::ParticleCloud& cloud, const model::CaseSpec& spec) {
    Eigen::AlignedBox<real, 3> box;
    real v0 = 0;
    for (index_t i = 0; i < cloud.size(); ++i) {
        box.extend(cloud.position()[i]);
        v0 = std::max(v0, cloud.velocity()[i].norm());
    }
    for (const auto& w : spec.walls) v0 = std::max(v0, w.velocity.norm());
    const real extent = box.isEmpty() ? 0 : box.diagonal().norm();
    return 10 * (std::sqrt(2 * spec.gravity.norm() * extent) + v0) + 1.0;
}

Worst worst_node(const model::ParticleCloud& cloud) {
    Worst w;
    for (index_t i = 0; i < cloud.size(); ++i) {
        if (cloud.is_fixed(i)) continue;
        const real s = cloud.velocity()[i].norm();
        const bool finite = std::isfinite(s) && std::isfinite(cloud.pressure()[i]) &&
                            cloud.position()[i].allFinite();
        if (!finite) return {i, s, false};
        if (s > w.speed || w.node == invalid_index) w = {i, s, true};
    }
    return w;
}

std::string describe_node(const model::ParticleCloud& cloud, const model::MaterialTable& m,
                          index_t i) {
    if (i < 0 || i >= cloud.size()) return "no moving node";
    const Vec3& x = cloud.position()[i];
    const index_t k = cloud.material()[i];
    return fmt::format("node {} ({}) at ({:.4g}, {:.4g}, {:.4g}), |v| = {:.3g} m/s", i,
                       k >= 0 && k < m.size() ? m[k].name : std::string("no material"), x.x(),
                       x.y(), x.z(), cloud.velocity()[i].norm());
}

std::string fastest_node(const model::ParticleCloud& cloud, const model::MaterialTable& m) {
    return describe_node(cloud, m, worst_node(cloud).node);
}

StepDiagnosis diagnose_step(const model::ParticleCloud& cloud,
                            const model::MaterialTable& materials, const solve::StepReport& report,
                            real limit, index_t step, real time, real picard_tol) {
    const Worst w = worst_node(cloud);
    StepDiagnosis d;
    if (!w.finite || w.speed > limit) {
        d.divergence =
            fmt::format("{} at {}",
                        w.finite ? fmt::format("|v| = {:.3g} m/s > {:.3g} m/s", w.speed, limit)
                                 : std::string("non-finite velocity, pressure or position"),
                        describe_node(cloud, materials, w.node));
    } else if (!report.picard_converged && !std::isfinite(report.picard_change)) {
        d.divergence = fmt::format("Picard change {} after {} iterations; fastest node: {}",
                                   report.picard_change, report.picard_iterations,
                                   describe_node(cloud, materials, w.node));
    } else if (!report.picard_converged) {
        d.warning = fmt::format(
            "step {} (t = {:.6g} s): Picard stopped after {} iterations at change {:.3g} "
            "(picard_tol {}); fastest node: {}",
            step, time, report.picard_iterations, report.picard_change, picard_tol,
            describe_node(cloud, materials, w.node));
    }
    return d;
}

std::string divergence_failure(index_t step, real time, const std::string& what, real outputs_until,
                               const std::filesystem::path& checkpoint,
                               std::optional<real> checkpoint_time) {
    return fmt::format(
        "diverged at step {}, t = {:.6g} s: {}; the outputs up to t = {:.6g} s are kept{}", step,
        time, what, outputs_until,
        checkpoint_time
            ? fmt::format(", and {} (t = {:.6g} s)", checkpoint.string(), *checkpoint_time)
            : std::string());
}

} // namespace frana::sim
