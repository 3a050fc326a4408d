// What the state file's writer and reader share: the checks of what a state may hold, and the
// content hash that read_state compares with the stored one. write_state is in
// io/state_h5_write.cpp, read_state in io/state_h5_read.cpp.
#include <algorithm>
#include <cstdint>
#include <span>
#include <string>

#include <fmt/format.h>

#include "io/hdf5_support.hpp"
#include "io/state_h5_detail.hpp"

namespace frana::io::state_h5 {

using h5::coefficients;

std::string bad_material(std::span<const index_t> material, std::size_t n_names) {
    const auto k = static_cast<index_t>(n_names);
    const auto bad =
        std::find_if(material.begin(), material.end(), [k](index_t m) { return m < -1 || m >= k; });
    if (bad == material.end()) return {};
    return fmt::format("node {} has material {}, but there are {} material names (expected -1 or "
                       "0..{})",
                       bad - material.begin(), *bad, k, k - 1);
}

std::string bad_solver_array(const SolverArray& a) {
    if (std::string problem = bad_link_name(a.name, "solver array"); !problem.empty())
        return problem;
    if (a.columns < 1 || a.values.size() % static_cast<std::size_t>(a.columns) != 0)
        return fmt::format("solver array {}: {} values do not fill rows of {} columns", a.name,
                           a.values.size(), a.columns);
    return {};
}

std::string bad_link_name(const std::string& name, const char* what) {
    if (name.empty() || name == "." || name.find('/') != std::string::npos)
        return fmt::format("{} name \"{}\" is not a valid HDF5 link name", what, name);
    return {};
}

namespace {

class ContentHash {
public:
    void add(const void* data, std::size_t bytes) {
        const auto* p = static_cast<const unsigned char*>(data);
        for (std::size_t i = 0; i < bytes; ++i) {
            h_ ^= p[i];
            h_ *= 1099511628211ULL;
        }
    }
    template <typename T>
    void add(std::span<const T> values) {
        add(values.data(), values.size_bytes());
    }
    [[nodiscard]] std::string hex() const { return fmt::format("{:016x}", h_); }

private:
    std::uint64_t h_ = 1469598103934665603ULL;
};

} // namespace

std::string content_hash(const StateHeader& h, const model::ParticleCloud& cloud,
                         std::span<const SolverArray> solver, std::span<const TextList> text) {
    ContentHash c;
    c.add(&h.time, sizeof h.time);
    c.add(&h.step, sizeof h.step);
    c.add(&h.dt, sizeof h.dt);
    c.add(coefficients(cloud.position()));
    c.add(coefficients(cloud.velocity()));
    c.add(cloud.pressure());
    c.add(cloud.material());
    c.add(cloud.flags());
    c.add(cloud.volume());
    c.add(coefficients(cloud.normal()));
    c.add(cloud.boundary());
    c.add(cloud.area());
    c.add(coefficients(cloud.acceleration()));
    c.add(cloud.pressure_rate());
    for (const SolverArray& a : solver) {
        c.add(a.name.data(), a.name.size());
        c.add(std::span<const real>(a.values));
    }
    for (const TextList& t : text) {
        c.add(t.name.data(), t.name.size());
        for (const std::string& v : t.values) c.add(v.data(), v.size() + 1); // with the NUL
    }
    return c.hex();
}

} // namespace frana::io::state_h5
