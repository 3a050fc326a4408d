#pragma once
// VTK XML output of a run (docs/design.md section 7): one .vtu per output step holding the nodes
// and the kept tetrahedra, and a .pvd time series that ParaView opens as one animated dataset. VTK
// itself stays in vtk_output.cpp.
#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "core/types.hpp"
#include "mesh/TetMesh.hpp"
#include "model/ParticleCloud.hpp"

namespace frana::io {

/// Writes the cloud and the kept tets of `mesh` as a VTK XML unstructured grid (binary, zlib,
/// appended raw data), atomically (atomic_file.hpp).
///
/// Points: every node of the cloud, in cloud order, so cells use particle indices directly.
/// Cells: the kept tets (VTK_TETRA), in the order of `mesh.kept`.
/// Point data: "velocity" (3), "pressure", "material" (int32, -1 = invalid_index for nodes
/// without a material, i.e. wall nodes), "flags" (uint8, the raw model::NodeFlag bits), the 0/1
/// uint8 arrays "free_surface", "wall", "basal", "isolated", "active" (for ParaView Threshold),
/// "volume" (nodal volume) and "normal" (3).
/// Cell data: "volume" (signed tet volume: positive for the positively oriented tets of the
/// mesh, so a negative value shows an inverted tet) and "material" (the most frequent material
/// of the tet's moving nodes, the smallest id on a tie, -1 if it has no moving node).
/// Field data: "time" (one double).
///
/// Throws InputError "FILE: cannot write (REASON)" if the file cannot be written, and
/// std::invalid_argument if a kept tet references a node outside the cloud.
void write_vtu(const std::filesystem::path& file, const model::ParticleCloud& cloud,
               const mesh::TetMesh& mesh, double time);

/// Where the local coordinates of a georeferenced case are (docs/design.md section 6).
struct Georeference {
    std::array<double, 3> origin{0, 0, 0}; ///< local (0, 0, 0) in the CRS
    std::string crs_wkt;
};

/// write_vtu, plus field data "origin" (3 doubles) and "crs_wkt" (one string) so that the file
/// can be placed back in its CRS (ParaView: Transform by the origin).
void write_vtu(const std::filesystem::path& file, const model::ParticleCloud& cloud,
               const mesh::TetMesh& mesh, double time, const Georeference& georeference);

/// One step of a .pvd time series.
struct PvdEntry {
    double time = 0;
    std::filesystem::path file; ///< the .vtu, relative to the folder of the .pvd
};

/// A ParaView .pvd time series. Each add() records one step and rewrites the whole .pvd
/// atomically, so the file on disk is complete after every step of a run (and after a crash).
class PvdSeries {
public:
    /// A series written to `pvd_file`, starting with `entries` (e.g. read_pvd() of the file
    /// of an interrupted run that is being resumed). Nothing is written before the first add().
    explicit PvdSeries(std::filesystem::path pvd_file, std::vector<PvdEntry> entries = {});

    /// Records that `vtu_file` (a path as given to write_vtu: absolute, or relative to the
    /// working directory) holds the state at `time`, and rewrites the .pvd. Steps already in the
    /// series at `time` or later are dropped first: a resumed run replaces what it recomputes.
    /// The series is unchanged if writing fails (InputError).
    void add(double time, const std::filesystem::path& vtu_file);

    [[nodiscard]] std::size_t size() const { return entries_.size(); }
    [[nodiscard]] const std::vector<PvdEntry>& entries() const { return entries_; }
    [[nodiscard]] const std::filesystem::path& file() const { return pvd_file_; }

private:
    std::filesystem::path pvd_file_;
    std::vector<PvdEntry> entries_;
};

/// The steps listed in a .pvd written by PvdSeries, in file order. Throws InputError if the file
/// cannot be read or a DataSet entry lacks a valid timestep or file.
[[nodiscard]] std::vector<PvdEntry> read_pvd(const std::filesystem::path& pvd_file);

/// What a .vtu written by write_vtu holds, read back (tests, restarts, postprocessing).
struct VtuContents {
    std::vector<Vec3> points;
    std::vector<Tet> cells;
    std::vector<real> pressure;
    std::vector<index_t> material;
    std::vector<std::uint8_t> flags;
    std::vector<Vec3> velocity;
    std::vector<real> volume; ///< nodal volume
    std::vector<Vec3> normal;
    std::vector<real> cell_volume;
    std::vector<index_t> cell_material;
    double time = 0;
    Georeference georeference; ///< field data "origin", "crs_wkt" if present (else zero, empty)
    /// Every point / cell array of the file by name, components interleaved, converted to real.
    std::map<std::string, std::vector<real>> point_arrays;
    std::map<std::string, std::vector<real>> cell_arrays;
};

/// Reads a .vtu written by write_vtu. Throws InputError "FILE: PROBLEM" if the file is missing,
/// not a readable VTK unstructured grid, has a cell that is not a tetrahedron or references a
/// missing point, or lacks one of the arrays above.
[[nodiscard]] VtuContents read_vtu(const std::filesystem::path& file);

} // namespace frana::io
