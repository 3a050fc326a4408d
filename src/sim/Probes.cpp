#include "sim/Probes.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <ostream>
#include <stdexcept>

#include <fmt/format.h>

#include "mesh/boundary.hpp"

namespace frana::sim {

namespace {

constexpr real nan = std::numeric_limits<real>::quiet_NaN();
constexpr real inf = std::numeric_limits<real>::infinity();

/// A node a material probe looks at: a moving node of that material that is not isolated.
bool probed(const model::ParticleCloud& cloud, index_t i, index_t material) {
    return cloud.material()[i] == material && !cloud.is_fixed(i) &&
           !cloud.has(i, model::NodeFlag::isolated);
}

real front(const model::ProbeSpec& p, const model::ParticleCloud& cloud) {
    const auto x = cloud.position();
    real best = p.minimum ? inf : -inf;
    bool found = false;
    for (index_t i = 0; i < cloud.size(); ++i) {
        if (!probed(cloud, i, p.material)) continue;
        const real c = x[i][p.axis];
        best = p.minimum ? std::min(best, c) : std::max(best, c);
        found = true;
    }
    return found ? best : nan;
}

real gauge(const model::ProbeSpec& p, const model::ParticleCloud& cloud) {
    const auto x = cloud.position();
    const real r2 = p.radius * p.radius;
    real top = -inf;
    bool found = false;
    for (index_t i = 0; i < cloud.size(); ++i) {
        if (!probed(cloud, i, p.material)) continue;
        const real dx = x[i].x() - p.point[0], dy = x[i].y() - p.point[1];
        if (dx * dx + dy * dy > r2) continue;
        top = std::max(top, x[i].z());
        found = true;
    }
    return found ? top : nan;
}

real kinetic(const model::ProbeSpec& p, const model::ParticleCloud& cloud,
             const model::MaterialTable& materials) {
    const auto v = cloud.velocity();
    const auto vol = cloud.volume();
    real sum = 0;
    for (index_t i = 0; i < cloud.size(); ++i)
        if (cloud.material()[i] == p.material && !cloud.is_fixed(i))
            sum += vol[i] * v[i].squaredNorm();
    return 0.5 * materials[p.material].density * sum;
}

Vec3 centroid(const model::ProbeSpec& p, const model::ParticleCloud& cloud) {
    const auto x = cloud.position();
    const auto vol = cloud.volume();
    Vec3 moment = Vec3::Zero();
    real total = 0;
    for (index_t i = 0; i < cloud.size(); ++i) {
        if (!probed(cloud, i, p.material)) continue;
        moment += vol[i] * x[i];
        total += vol[i];
    }
    return total > 0 ? Vec3(moment / total) : Vec3::Constant(nan);
}

/// Squared horizontal distance from (x, y) to the segment a-b.
real distance2_to_segment(real x, real y, const std::array<std::array<real, 2>, 2>& line) {
    const real ax = line[0][0], ay = line[0][1];
    const real dx = line[1][0] - ax, dy = line[1][1] - ay;
    const real length2 = dx * dx + dy * dy;
    const real s =
        length2 > 0 ? std::clamp(((x - ax) * dx + (y - ay) * dy) / length2, 0.0, 1.0) : 0.0;
    const real ex = x - (ax + s * dx), ey = y - (ay + s * dy);
    return ex * ex + ey * ey;
}

real runup(const model::ProbeSpec& p, const Envelope* envelope) {
    if (envelope == nullptr) return nan;
    const auto& position = envelope->data().position;
    const real w2 = p.width * p.width;
    real top = -inf;
    bool found = false;
    for (index_t b = 0; b < envelope->rows(); ++b) {
        if (!(envelope->flow_height(b, p.material) > 0)) continue;
        const Vec3& x = position[static_cast<std::size_t>(b)];
        if (distance2_to_segment(x.x(), x.y(), p.line) > w2) continue;
        top = std::max(top, x.z());
        found = true;
    }
    return found ? top : nan;
}

/// A CSV value: the shortest decimal form that reads back to the same double; "nan" for any
/// NaN (fmt would write "-nan" for a negative one).
void append(fmt::memory_buffer& out, real value) {
    if (std::isnan(value))
        fmt::format_to(std::back_inserter(out), "nan");
    else
        fmt::format_to(std::back_inserter(out), "{}", value);
}

} // namespace

ProbeSet::ProbeSet(std::vector<model::ProbeSpec> probes, const model::MaterialTable& materials)
    : probes_(std::move(probes)) {
    for (const model::ProbeSpec& p : probes_) {
        if (model::needs_material(p.kind) && (p.material < 0 || p.material >= materials.size()))
            throw std::invalid_argument(
                fmt::format("probe \"{}\": material id {} is not one of the {} materials", p.name,
                            p.material, materials.size()));
        needs_wall_forces_ = needs_wall_forces_ || p.kind == model::ProbeKind::force;
        needs_volumes_ = needs_volumes_ || p.kind == model::ProbeKind::volume;
        for (std::string& c : model::column_names(p)) columns_.push_back(std::move(c));
    }
    row_.assign(columns_.size(), nan);
    min_.assign(columns_.size(), nan);
    max_.assign(columns_.size(), nan);
}

std::span<const real> ProbeSet::sample(real time, const model::ParticleCloud& cloud,
                                       const mesh::TetMesh& mesh,
                                       const model::MaterialTable& materials,
                                       std::span<const Vec3> wall_forces,
                                       const Envelope* envelope) {
    using model::ProbeKind;
    if (needs_volumes_) volumes_ = mesh::kept_volume_by_material(mesh, cloud, materials.size());
    std::size_t c = 0;
    for (const model::ProbeSpec& p : probes_) {
        switch (p.kind) {
        case ProbeKind::front:
            row_[c++] = front(p, cloud);
            break;
        case ProbeKind::gauge:
            row_[c++] = gauge(p, cloud);
            break;
        case ProbeKind::volume:
            row_[c++] = volumes_[static_cast<std::size_t>(p.material)];
            break;
        case ProbeKind::kinetic:
            row_[c++] = kinetic(p, cloud, materials);
            break;
        case ProbeKind::runup:
            row_[c++] = runup(p, envelope);
            break;
        case ProbeKind::centroid: {
            const Vec3 x = centroid(p, cloud);
            for (int k = 0; k < 3; ++k) row_[c++] = x[k];
            break;
        }
        case ProbeKind::force: {
            if (p.wall < 0 || static_cast<std::size_t>(p.wall) >= wall_forces.size())
                throw std::invalid_argument(
                    fmt::format("probe \"{}\": no force for wall id {} ({} wall forces given)",
                                p.name, p.wall, wall_forces.size()));
            const Vec3& f = wall_forces[static_cast<std::size_t>(p.wall)];
            for (int k = 0; k < 3; ++k) row_[c++] = f[k];
            break;
        }
        }
    }
    for (std::size_t k = 0; k < row_.size(); ++k) {
        const real value = row_[k];
        if (std::isnan(value)) continue;
        min_[k] = std::isnan(min_[k]) ? value : std::min(min_[k], value);
        max_[k] = std::isnan(max_[k]) ? value : std::max(max_[k], value);
    }
    time_ = time;
    ++samples_;
    return row_;
}

void ProbeSet::restore(const ProbeState& s) {
    const std::size_t n = columns_.size();
    if (s.row.size() != n || s.min.size() != n || s.max.size() != n || s.samples < 0)
        throw std::invalid_argument(
            fmt::format("probe state of {} / {} / {} values (row / min / max) for {} columns",
                        s.row.size(), s.min.size(), s.max.size(), n));
    samples_ = s.samples;
    time_ = s.time;
    row_ = s.row;
    min_ = s.min;
    max_ = s.max;
}

std::vector<ColumnSummary> ProbeSet::summary() const {
    std::vector<ColumnSummary> out;
    out.reserve(columns_.size());
    for (std::size_t k = 0; k < columns_.size(); ++k)
        out.push_back({columns_[k], min_[k], max_[k], row_[k]});
    return out;
}

std::string ProbeSet::header() const {
    fmt::memory_buffer out;
    fmt::format_to(std::back_inserter(out), "time");
    for (const std::string& c : columns_) fmt::format_to(std::back_inserter(out), ",{}", c);
    return fmt::to_string(out);
}

std::string ProbeSet::row() const {
    fmt::memory_buffer out;
    append(out, time_);
    for (real value : row_) {
        out.push_back(',');
        append(out, value);
    }
    return fmt::to_string(out);
}

void ProbeSet::write_header(std::ostream& out) const {
    out << header() << '\n';
}

void ProbeSet::write_row(std::ostream& out) const {
    out << row() << '\n';
}

} // namespace frana::sim
