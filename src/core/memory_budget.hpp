#pragma once
// The memory guard: before a case is seeded, its node count and the peak memory of its run are
// estimated from the geometry, and a case that would not fit in the memory this process may use
// is refused with one line (docs/reliability.md, "Memory"). After a run, the peak resident size
// is reported per node (summary.json).
//
// The estimate: the walls and sliding surfaces are sampled at spacing h and the bodies filled on
// a lattice of spacing h, so the cloud has nodes(h) = area / h^2 + volume / h^3. Most wall and
// basal nodes stay out of the mesh; the mesh has the bodies' particles and the wall and basal
// nodes they touch, mesh_nodes(h) = min(nodes(h), mesh_per_particle * volume / h^3). The peak
// is base_bytes + bytes_per_node * nodes + bytes_per_mesh_node * mesh_nodes, the constants
// measured below.
#include <string>

namespace frana {

/// Peak resident memory of `frana run` (summary.json's `memory`), fitted by least squares to
/// four lab cases at 1 and 2 threads: the dam break at L/25 (19,677 nodes, 9,792 in the mesh,
/// 165 MiB), the 45-degree chute at paper (111,070 / 23,674, 364 MiB), the reservoir slide at
/// paper (29,079 / 23,945, 328 MiB) and the impulse wave at paper (99,010 / 59,160, 666 MiB);
/// the fit is within 8 % of each.
inline constexpr double base_bytes = 82e6;
inline constexpr double bytes_per_node = 660;       ///< every node of the cloud
inline constexpr double bytes_per_mesh_node = 9400; ///< a node in the mesh, and its tets
/// Nodes in the first mesh per body particle in the same cases: 1.09 (the chute) to 1.57 (the
/// dam break's tank).
inline constexpr double mesh_per_particle = 1.6;

/// What a case asks of the spacing h: the sampled surfaces' area (m2) and the filled volume (m3).
struct NodeDemand {
    double area = 0;
    double volume = 0;
    /// Nodes of the cloud at spacing h (> 0).
    [[nodiscard]] double nodes(double h) const { return area / (h * h) + volume / (h * h * h); }
    /// Nodes in the mesh at spacing h.
    [[nodiscard]] double mesh_nodes(double h) const;
    /// Estimated peak memory of a run at spacing h, bytes.
    [[nodiscard]] double peak_bytes(double h) const;
    /// The smallest spacing at which at most `count` nodes are asked for (0 if nothing is).
    [[nodiscard]] double spacing_for_nodes(double count) const;
    /// The smallest spacing whose peak_bytes is at most `bytes` (0 if none is).
    [[nodiscard]] double spacing_for_bytes(double bytes) const;
};

/// Estimated peak memory of a run whose cloud has `nodes` nodes, `mesh_nodes` of them in the
/// mesh, bytes.
[[nodiscard]] inline double estimated_peak_bytes(double nodes, double mesh_nodes) {
    return base_bytes + bytes_per_node * nodes + bytes_per_mesh_node * mesh_nodes;
}

/// The memory this process may still take, bytes, and what sets it.
struct MemoryLimit {
    double bytes = 0;
    std::string source; ///< "available memory", "the cgroup's limit", "ulimit -v"
};

/// The least of the system's available memory (/proc/meminfo), the cgroup's limit less its
/// anonymous memory (v2 or v1) and the address-space limit (RLIMIT_AS) less this process's size.
[[nodiscard]] MemoryLimit memory_limit();

/// Peak resident set size of this process so far, bytes (0 if the system does not say).
[[nodiscard]] double peak_resident_bytes();

/// Throws InputError naming `file` and `key` (where the spacing h was set) when the nodes the
/// case asks for at h would not fit in `limit`, or would not fit in the node index; the line
/// gives the count, the estimate, the limit and the smallest spacing that would fit.
void check_memory_budget(const NodeDemand& demand, double h, const std::string& file,
                         const std::string& key, const MemoryLimit& limit);

/// The same against this process's memory_limit().
void check_memory_budget(const NodeDemand& demand, double h, const std::string& file,
                         const std::string& key);

/// "1.5 GiB", "830 MiB": a size for messages.
[[nodiscard]] std::string memory_text(double bytes);

} // namespace frana
