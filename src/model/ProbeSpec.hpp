#pragma once
// A [[probe]] of the case file (docs/design.md sections 5 and 7): a quantity sampled after every
// step and written as one or three columns of probes.csv. Declared here, read by io/case_toml,
// evaluated by sim/Probes. Indices are 0-based (the case file numbers walls from 1).
#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "core/types.hpp"

namespace frana::model {

enum class ProbeKind {
    front,    ///< max (or min) coordinate of a material's nodes along an axis
    gauge,    ///< height of a material's free surface above a horizontal point
    force,    ///< resultant force of the flow on a wall
    volume,   ///< mesh volume of a material
    kinetic,  ///< kinetic energy of a material
    centroid, ///< volume-weighted mean position of a material's nodes
    runup,    ///< highest basal node wetted by a water material near a line
};

/// The name of a kind as the case file spells it ("front", "gauge", ...).
[[nodiscard]] constexpr std::string_view to_string(ProbeKind k) {
    switch (k) {
    case ProbeKind::front:
        return "front";
    case ProbeKind::gauge:
        return "gauge";
    case ProbeKind::force:
        return "force";
    case ProbeKind::volume:
        return "volume";
    case ProbeKind::kinetic:
        return "kinetic";
    case ProbeKind::centroid:
        return "centroid";
    case ProbeKind::runup:
        return "runup";
    }
    return "?";
}

/// Number of probes.csv columns of a kind: vectors (force, centroid) have three.
[[nodiscard]] constexpr int column_count(ProbeKind k) {
    return k == ProbeKind::force || k == ProbeKind::centroid ? 3 : 1;
}

/// Whether a kind is about one material (every kind but force).
[[nodiscard]] constexpr bool needs_material(ProbeKind k) {
    return k != ProbeKind::force;
}

struct ProbeSpec {
    std::string name; ///< unique; the CSV column, or the prefix of "<name>.x/.y/.z"
    ProbeKind kind = ProbeKind::front;
    index_t material = invalid_index; ///< material id (every kind but force)
    int axis = 0;                     ///< front: 0, 1, 2 = x, y, z
    bool minimum = false;             ///< front: the minimum along the axis ("-x") instead
    std::array<real, 2> point{0, 0};  ///< gauge: horizontal position (x, y), m
    real radius = 0;                  ///< gauge: horizontal search radius, m, > 0
    index_t wall = invalid_index;     ///< force: wall id
    /// runup: the ends (x, y) of the horizontal segment along which run-up is measured, m
    std::array<std::array<real, 2>, 2> line{{{0, 0}, {0, 0}}};
    real width = 0; ///< runup: horizontal distance from the segment, m, > 0
};

/// The probes.csv columns of a probe: its name, or "<name>.x", "<name>.y", "<name>.z" for the
/// three-column kinds.
[[nodiscard]] std::vector<std::string> column_names(const ProbeSpec& probe);

} // namespace frana::model
