#pragma once
// OUT/envelope.vtu: the envelope of a run (io/envelope_h5.hpp) for ParaView and QGIS-free
// inspection, one VTK vertex per basal node. VTK itself stays in envelope_vtu.cpp.
//
// Points: the basal nodes' positions (local coordinates), in row order.
// Cells: one VTK_VERTEX per point.
// Point data: "normal" (3), "area", "surface" (int32), "initial_water_elevation",
// "max_surface_elevation", "max_speed", "wetted" (uint8), per material NAME
// "max_flow_height.NAME", "flow_height.NAME", "arrival_time.NAME" (NaN: never), and for a
// [gis] case "grid_ij" (2 x int32).
// Field data: "time", "spacing", "still_water_level", "arrival_threshold", "origin" (3),
// "crs_wkt" (string), "case_name" (string).
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "core/types.hpp"
#include "io/envelope_h5.hpp"

namespace frana::io {

/// Writes the file atomically (atomic_file.hpp). Throws InputError "FILE: cannot write (REASON)"
/// if it cannot be written, std::invalid_argument if the arrays' sizes disagree.
void write_envelope_vtu(const std::filesystem::path& file, const EnvelopeData& data);

/// What an envelope.vtu holds, read back (tests, inspection).
struct EnvelopeVtuContents {
    std::vector<Vec3> points;
    index_t vertices = 0; ///< VTK_VERTEX cells
    /// Every point / field array by name, components interleaved, converted to real.
    std::map<std::string, std::vector<real>> point_arrays;
    std::map<std::string, std::vector<real>> field_arrays;
    std::string crs_wkt;
};

/// Reads a file written by write_envelope_vtu. Throws InputError "FILE: PROBLEM" if it is
/// missing or not a readable VTK unstructured grid.
[[nodiscard]] EnvelopeVtuContents read_envelope_vtu(const std::filesystem::path& file);

} // namespace frana::io
