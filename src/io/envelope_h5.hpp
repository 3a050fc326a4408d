#pragma once
// OUT/envelope.h5: what a run leaves on its sliding surface, accumulated at every step so that
// maps can be drawn without a full time series (docs/design.md sections 7 and 8). `frana run`
// writes it (sim/Envelope) at every output and at the end; `frana post` reads it (postprocess/).
// The same arrays also travel in the checkpoint, so a resumed run continues the maxima.
//
// One row per basal node, in the order the run created them (basal nodes are never removed).
// Heights are vertical: the length of the vertical line above the node that lies inside the
// kept mesh, counted for a material by the share of that material among a tet's moving nodes.
// Integrated over the plan area, a material's flow height gives its mesh volume.
//
// Layout (HDF5, 1.8 file format):
//
//   /                  attributes
//                        format          string "frana-envelope"
//                        format_version  int32  1 (envelope_format_version)
//                        case_name, frana_version, crs_wkt   UTF-8 strings
//                        origin          double[3]  georeferenced origin of local coordinates
//                        time            double, s: time of the last update
//                        spacing         double, m: the run's h
//                        still_water_level  double, m (local z): the reservoir level of a [gis]
//                                        case, otherwise the highest initial water surface;
//                                        NaN when the case has no water
//                        arrival_threshold  double, m: flow height that counts as arrival
//   /materials         k strings: material names by id
//   /water             k uint8: 1 for the materials that count as water
//   /grid/             optional group, [gis] cases only: attributes nx, ny (int64), x0, y0,
//                      spacing (double, local m): the node grid of io/gis_h5.hpp; dataset
//                      ij  n x 2 int64: the grid node (i, j) of each basal node
//   /basal/
//     position             n x 3 double, m (local)
//     normal               n x 3 double (upward unit normal of the surface)
//     area                 n     double, m2 (tributary area on the surface)
//     surface              n     int32  (index of the [[basal]] surface)
//     initial_water_elevation  n double, m: water surface above the node at t = 0 (NaN: dry)
//     max_flow_height      n x k double, m: the maximum in time of each material's height
//     flow_height          n x k double, m: each material's height at `time` (the deposit)
//     max_surface_elevation  n double, m: highest z of the water above the node (NaN: never wet)
//     max_speed            n     double, m/s: fastest node in the column above the node
//     arrival_time         n x k double, s: first time the height exceeded arrival_threshold
//                          (NaN: never)
//     wetted               n     uint8: 1 if water ever stood above the node
//
// Readers ignore what they do not know; a change to anything listed bumps format_version.
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace frana::io {

inline constexpr std::int32_t envelope_format_version = 1;

/// The node grid of a [gis] case: basal node b sits on grid node ij[b].
struct EnvelopeGrid {
    std::int64_t nx = 0, ny = 0;
    double x0 = 0, y0 = 0, spacing = 0;
    std::vector<std::array<std::int64_t, 2>> ij;
    bool operator==(const EnvelopeGrid&) const = default;
};

struct EnvelopeData {
    // header
    std::string case_name;
    std::string frana_version;
    std::string crs_wkt;
    std::array<double, 3> origin{0, 0, 0};
    double time = 0;
    double spacing = 0;
    double still_water_level = 0; // NaN without water
    double arrival_threshold = 0;
    std::vector<std::string> materials; ///< k names
    std::vector<std::uint8_t> water;    ///< k flags
    std::optional<EnvelopeGrid> grid;

    // per basal node (n rows); n x k arrays are row-major: [b * k + m]
    std::vector<Vec3> position;
    std::vector<Vec3> normal;
    std::vector<real> area;
    std::vector<std::int32_t> surface;
    std::vector<real> initial_water_elevation;
    std::vector<real> max_flow_height;
    std::vector<real> flow_height;
    std::vector<real> max_surface_elevation;
    std::vector<real> max_speed;
    std::vector<real> arrival_time;
    std::vector<std::uint8_t> wetted;

    [[nodiscard]] index_t nodes() const { return static_cast<index_t>(position.size()); }
    [[nodiscard]] index_t material_count() const { return static_cast<index_t>(materials.size()); }
};

/// Writes the file (the caller renames a temporary into place, io/atomic_file). Throws
/// OutputFailure naming the file when it cannot be written, InputError when the arrays'
/// sizes disagree.
void write_envelope(const std::filesystem::path& file, const EnvelopeData& data);

/// Reads a file written by write_envelope. Throws InputError "FILE: what is wrong" for a
/// missing, foreign, truncated or inconsistent file.
[[nodiscard]] EnvelopeData read_envelope(const std::filesystem::path& file);

} // namespace frana::io
