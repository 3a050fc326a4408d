#pragma once
// The particle state file: every node of a run with its arrays, plus what is needed to tell
// which case, version and time it belongs to. `frana prepare` writes OUT/case.h5 (the initial
// node sets) with it; the checkpoint OUT/checkpoint.h5 is the same layout plus the solver state
// in /solver, so a checkpoint can be inspected with the same tools and read by the same code.
//
// Layout (HDF5, written in the 1.8 file format so that any HDF5 >= 1.8 reads it):
//
//   /                 attributes
//                       format          string  "frana-state"
//                       format_version  int32   1 (state_format_version)
//                       case_name, frana_version, case_hash, crs_wkt   UTF-8 strings
//                       origin          double[3]  georeferenced origin of the local coordinates
//                       time  double, s;   step  int64;   dt  double, s
//   /particles/       group, attribute count (int64) = n, one row per node, in cloud order:
//                       position  n x 3 double, m (local coordinates)
//                       velocity  n x 3 double, m/s
//                       pressure  n     double, Pa
//                       material  n     int32  (material id, -1 for wall and basal nodes)
//                       flags     n     uint8  (model::NodeFlag bits, mesh-state bits included)
//                       volume    n     double, m3
//                       normal    n x 3 double
//                       boundary  n     int32  (wall / basal surface id, -1 for particles)
//   /materials        dataset of k fixed-length UTF-8 strings: the material names by id
//                     (readers also accept variable-length strings)
//   /solver/          optional group: one double dataset per SolverArray, rows x columns
//                     (1-D when columns = 1); absent in case.h5
//   /text/            optional group: one dataset of strings per TextList (a checkpoint's
//                     warnings so far); absent in case.h5
//   /                 attribute content_hash  string, 16 hex digits: FNV-1a over the header's
//                     time, step and dt and the bytes of every array above in this order;
//                     read_state refuses a file whose content does not match it (a bit flipped
//                     in a double that HDF5's own metadata checks cannot see). Optional: files
//                     without it are read unchecked.
//
// Arrays longer than one chunk (32768 rows) are chunked and compressed (shuffle + deflate);
// shorter ones are contiguous. Doubles are stored as IEEE little-endian, so they round-trip
// bitwise. Readers ignore attributes and objects they do not know, so later versions may add
// some without changing format_version; a change to anything listed above bumps it.
#include <array>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "core/types.hpp"
#include "frana/version.hpp"
#include "model/ParticleCloud.hpp"

namespace frana::io {

/// Version of the layout above; read_state refuses any other.
inline constexpr std::int32_t state_format_version = 1;

/// What a state file says about itself, besides the node arrays.
struct StateHeader {
    std::string case_name;
    std::string frana_version = frana::version_string; ///< version that wrote the file
    std::string case_hash;                 ///< opaque, given by the caller (hash of the case file)
    std::string crs_wkt;                   ///< CRS of the case as WKT; empty for local cases
    std::array<double, 3> origin{0, 0, 0}; ///< georeferenced origin of the local coordinates
    double time = 0;                       ///< simulated time, s
    std::int64_t step = 0;                 ///< time steps done
    double dt = 0;                         ///< time step to continue with, s
    std::vector<std::string> material_names; ///< by material id

    bool operator==(const StateHeader&) const = default;
};

/// A named array of doubles, rows x columns, row-major: solver state a checkpoint carries beside
/// the particle arrays (previous velocities, envelopes, ...). Stored as /solver/NAME.
struct SolverArray {
    std::string name; ///< an HDF5 link name: not empty, no '/', not "."
    index_t columns = 1;
    std::vector<real> values; ///< size is a multiple of columns

    bool operator==(const SolverArray&) const = default; // note: NaN != NaN
};

/// Writes the header, every array of the cloud and the solver arrays to `file`, atomically
/// (write_atomically: a reader never sees a partial file, a failed write leaves none; the
/// temporary is fsync'ed before the rename, so after a crash of the machine the file on disk is
/// still the previous complete one or the new complete one).
/// Throws InputError "FILE: cannot write OBJECT (REASON)" if the file cannot be written, and
/// std::invalid_argument if the data cannot be a valid state (a material id without a name in
/// header.material_names, a malformed SolverArray): read_state would refuse such a file.
void write_state(const std::filesystem::path& file, const StateHeader& header,
                 const model::ParticleCloud& cloud, std::span<const SolverArray> solver = {});

/// A named list of strings a checkpoint carries beside the arrays. Stored as /text/NAME.
struct TextList {
    std::string name; ///< an HDF5 link name: not empty, no '/', not "."
    std::vector<std::string> values;

    bool operator==(const TextList&) const = default;
};

/// Like write_state above, with string lists in /text as well.
void write_state(const std::filesystem::path& file, const StateHeader& header,
                 const model::ParticleCloud& cloud, std::span<const SolverArray> solver,
                 std::span<const TextList> text);

struct State {
    StateHeader header;
    model::ParticleCloud cloud;
    std::vector<SolverArray> solver; ///< the arrays of /solver in name order; empty if none
    std::vector<TextList> text;      ///< the lists of /text in name order; empty if none
};

/// Reads a file written by write_state back: the cloud is rebuilt exactly (bitwise doubles, the
/// raw flags including mesh-state bits, same node order). Throws InputError "FILE: ..." if the
/// file is missing, not HDF5, not a frana state file, of another format_version, lacks an
/// object, has arrays of inconsistent lengths or types, cannot be read (truncated, corrupt), or
/// holds data that does not match its content_hash.
[[nodiscard]] State read_state(const std::filesystem::path& file);

} // namespace frana::io
