#include "core/memory_budget.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include <sys/resource.h>

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/types.hpp"

namespace frana {

namespace {

/// A limit at or above this is "no limit" (cgroup v1 writes 2^63 rounded to a page).
constexpr double unlimited = 1e18;

/// The first number after `key` in a "Key: value kB" file such as /proc/meminfo, in bytes.
double proc_field_bytes(const char* file, const std::string& key) {
    std::ifstream in(file);
    std::string line;
    while (std::getline(in, line))
        if (line.compare(0, key.size(), key) == 0) {
            std::istringstream s(line.substr(key.size()));
            double kib = -1;
            s >> kib;
            return kib >= 0 ? 1024 * kib : -1;
        }
    return -1;
}

/// A single number in a file (cgroup's memory.max or memory.current); -1 if absent or "max".
double file_number(const std::string& file) {
    std::ifstream in(file);
    double x = -1;
    if (!(in >> x)) return -1;
    return x;
}

/// The value of `key` in a cgroup's memory.stat ("key value" lines, bytes); -1 if absent.
double stat_bytes(const std::string& file, const std::string& key) {
    std::ifstream in(file);
    std::string name;
    double value = 0;
    while (in >> name >> value)
        if (name == key) return value;
    return -1;
}

/// What the cgroup of this process still allows, bytes (-1: no limit found). Its usage counts
/// the page cache, which the kernel reclaims before it refuses memory: only the anonymous
/// memory (memory.stat's anon, or total_rss in v1) is taken off the limit, as MemAvailable
/// does for the whole machine.
double cgroup_headroom() {
    // v2: "0::/path" in /proc/self/cgroup, the files under /sys/fs/cgroup/path.
    std::ifstream in("/proc/self/cgroup");
    std::string line;
    while (std::getline(in, line))
        if (line.rfind("0::", 0) == 0) {
            const std::string dir = "/sys/fs/cgroup" + line.substr(3);
            const double max = file_number(dir + "/memory.max");
            if (!(max > 0 && max < unlimited)) continue;
            double used = stat_bytes(dir + "/memory.stat", "anon");
            if (used < 0) used = file_number(dir + "/memory.current");
            return max - std::max(0.0, used);
        }
    // v1: the memory controller's own hierarchy.
    const std::string dir = "/sys/fs/cgroup/memory";
    const double max = file_number(dir + "/memory.limit_in_bytes");
    if (!(max > 0 && max < unlimited)) return -1;
    double used = stat_bytes(dir + "/memory.stat", "total_rss");
    if (used < 0) used = file_number(dir + "/memory.usage_in_bytes");
    return max - std::max(0.0, used);
}

/// The address-space limit (ulimit -v) less what this process has mapped (-1: none).
double address_space_headroom() {
    rlimit r{};
    if (getrlimit(RLIMIT_AS, &r) != 0 || r.rlim_cur == RLIM_INFINITY) return -1;
    const double size = proc_field_bytes("/proc/self/status", "VmSize:");
    return static_cast<double>(r.rlim_cur) - std::max(0.0, size);
}

/// x > 0 rounded up to three significant digits: a spacing offered as "at least" must fit.
double round_up(double x) {
    const double unit = std::pow(10.0, std::floor(std::log10(x)) - 2);
    return std::ceil(x / unit) * unit;
}

/// The smallest h with f(h) <= target for f decreasing in h (f -> infinity as h -> 0): bisection
/// on log h over [1e-12, 1e12] m, to a relative 1e-12; 0 when even 1e12 m does not reach it.
template <typename F>
double smallest_spacing(F&& f, double target) {
    double lo = 1e-12, hi = 1e12;
    if (f(hi) > target) return 0;
    while (hi > lo * (1 + 1e-12)) {
        const double mid = std::sqrt(lo * hi);
        (f(mid) > target ? lo : hi) = mid;
    }
    return hi;
}

} // namespace

double NodeDemand::mesh_nodes(double h) const {
    return std::min(nodes(h), mesh_per_particle * volume / (h * h * h));
}

double NodeDemand::peak_bytes(double h) const {
    return estimated_peak_bytes(nodes(h), mesh_nodes(h));
}

double NodeDemand::spacing_for_nodes(double count) const {
    if (area <= 0 && volume <= 0) return 0;
    return smallest_spacing([this](double h) { return nodes(h); }, count);
}

double NodeDemand::spacing_for_bytes(double bytes) const {
    if ((area <= 0 && volume <= 0) || bytes <= base_bytes) return 0;
    return smallest_spacing([this](double h) { return peak_bytes(h); }, bytes);
}

MemoryLimit memory_limit() {
    MemoryLimit m{proc_field_bytes("/proc/meminfo", "MemAvailable:"), "available memory"};
    if (m.bytes < 0) m = {unlimited, "available memory"};
    const double cgroup = cgroup_headroom();
    if (cgroup >= 0 && cgroup < m.bytes) m = {cgroup, "the cgroup's memory limit"};
    const double as = address_space_headroom();
    if (as >= 0 && as < m.bytes) m = {as, "the address-space limit (ulimit -v)"};
    m.bytes = std::max(0.0, m.bytes);
    return m;
}

double peak_resident_bytes() {
    const double hwm = proc_field_bytes("/proc/self/status", "VmHWM:");
    if (hwm >= 0) return hwm;
    rusage u{};
    if (getrusage(RUSAGE_SELF, &u) != 0) return 0;
    return 1024.0 * static_cast<double>(u.ru_maxrss); // kilobytes on Linux
}

std::string memory_text(double bytes) {
    constexpr double kib = 1024, mib = kib * 1024, gib = mib * 1024, tib = gib * 1024;
    if (bytes >= tib) return fmt::format("{:.3g} TiB", bytes / tib);
    if (bytes >= gib) return fmt::format("{:.3g} GiB", bytes / gib);
    if (bytes >= mib) return fmt::format("{:.3g} MiB", bytes / mib);
    return fmt::format("{:.3g} KiB", bytes / kib);
}

void check_memory_budget(const NodeDemand& demand, double h, const std::string& file,
                         const std::string& key, const MemoryLimit& limit) {
    // A Delaunay mesh has about 6.5 tets per node, indexed by index_t like the nodes.
    constexpr double index_nodes = std::numeric_limits<index_t>::max() / 8.0;
    const double nodes = demand.nodes(h);
    const double bytes = demand.peak_bytes(h);
    const bool indexable = nodes <= index_nodes;
    if (indexable && bytes <= limit.bytes) return;
    // The spacing that meets both bounds, rounded up: offered as "at least", it must fit.
    const double h_min =
        std::max(demand.spacing_for_nodes(index_nodes), demand.spacing_for_bytes(limit.bytes));
    const std::string at_least =
        h_min > 0 ? fmt::format("a spacing of at least {:.3g} m", round_up(h_min))
                  : std::string("a larger spacing");
    if (bytes <= limit.bytes)
        throw_input_error(file, key,
                          fmt::format("{:.6g} m asks for about {:.3g} nodes, more than the "
                                      "{:.3g} a run can index",
                                      h, nodes, index_nodes),
                          at_least + " or a smaller domain");
    throw_input_error(file, key,
                      fmt::format("{:.6g} m asks for about {:.3g} nodes, an estimated {} at "
                                  "peak, but {} is {}",
                                  h, nodes, memory_text(bytes), limit.source,
                                  memory_text(limit.bytes)),
                      at_least + " on this machine, or a smaller domain");
}

void check_memory_budget(const NodeDemand& demand, double h, const std::string& file,
                         const std::string& key) {
    check_memory_budget(demand, h, file, key, memory_limit());
}

} // namespace frana
