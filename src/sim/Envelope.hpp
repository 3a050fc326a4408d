#pragma once
// The envelopes of a run on its sliding surfaces (docs/design.md section 7, io/envelope_h5.hpp):
// per basal node the maximum in time of each material's flow height, the highest water surface, the
// fastest flow above it, the first arrival of each material and whether water ever stood there.
// Updated after every step from the cloud and the kept tets of the step's mesh; written as
// OUT/envelope.h5 and OUT/envelope.vtu; carried by the checkpoint (EnvelopeState).
//
// Definitions (docs/envelope.md):
// - the column of basal node b is the vertical line up from its position. It starts at the
//   node; a tet whose part of the line ends less than 1e-9 h above the node (one that only
//   touches the node, or lies below it) is not in the column;
// - the flow height of material m is the length of the column inside kept tets, each tet's
//   piece counted by the share of m among the tet's moving nodes. A vertical ray exactly on a
//   shared face or edge of tets (a lattice node above a basal node) is taken an infinitesimal
//   step off it in a fixed direction, so exactly one tet of a conforming layer counts it.
//   Integrated over the plan area, a material's flow height gives its mesh volume
//   (mesh::kept_volume_by_material);
// - the water surface is the highest z of the column inside a tet with a water node; a node
//   is wetted once the summed height of the water materials is > 0;
// - the speed is the largest |v| among the moving nodes of the tets in the column;
// - material m arrives when its height exceeds arrival_threshold = 0.1 h.
// Rows are the basal nodes in cloud order when the envelope was made (creation order: the
// cloud only appends nodes, removes moving ones and keeps the order of the rest).
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/types.hpp"
#include "io/envelope_h5.hpp"
#include "mesh/TetMesh.hpp"
#include "model/HeightField.hpp"
#include "model/Material.hpp"
#include "model/ParticleCloud.hpp"

namespace frana::sim {

/// What an envelope is made with besides the cloud and the materials.
struct EnvelopeOptions {
    std::string case_name;
    std::string crs_wkt;
    std::array<double, 3> origin{0, 0, 0}; ///< georeferenced origin of the local coordinates
    real spacing = 0;                      ///< the case's h, m (> 0)
    /// The still-water level in local z (a [gis] case: its highest reservoir level); none: the
    /// highest initial water surface over the basal nodes, NaN without water.
    std::optional<real> still_water_level;
    /// The [gis] node grid the basal nodes were sampled on: each row gets its grid node (i, j).
    const model::HeightField* grid = nullptr;
};

/// The part of an envelope that changes during a run: what a checkpoint carries so that a
/// resumed run continues the maxima. n x k arrays are row-major [b * k + m].
struct EnvelopeState {
    bool started = false; ///< the first update (t = 0) was done
    real time = 0;
    real still_water_level = 0;
    std::vector<real> initial_water_elevation;
    std::vector<real> max_flow_height;
    std::vector<real> flow_height;
    std::vector<real> max_surface_elevation;
    std::vector<real> max_speed;
    std::vector<real> arrival_time;
    std::vector<std::uint8_t> wetted;
};

/// Cost of the updates so far, for the log.
struct EnvelopeTimings {
    index_t updates = 0;
    double seconds = 0;
};

class Envelope {
public:
    Envelope() = default;
    /// Rows for the basal nodes of `cloud` in cloud order, no update yet. Throws
    /// std::invalid_argument for spacing <= 0.
    Envelope(const model::ParticleCloud& cloud, const model::MaterialTable& materials,
             EnvelopeOptions options);

    [[nodiscard]] index_t rows() const { return data_.nodes(); }
    [[nodiscard]] bool empty() const { return rows() == 0; }
    [[nodiscard]] bool started() const { return started_; }
    /// The arrays as written to envelope.h5 (time: of the last update).
    [[nodiscard]] const io::EnvelopeData& data() const { return data_; }
    /// The cloud index of each row.
    [[nodiscard]] std::span<const index_t> nodes() const { return node_; }

    /// Takes the state of the step at `time`: the cloud and the kept tets of the mesh it was
    /// solved on (the tets index the cloud). The first update also sets the initial water
    /// elevations (and the still-water level when the options gave none). If the cloud was
    /// compacted since the last call, the rows are found again first (reindex).
    void update(real time, const model::ParticleCloud& cloud, const mesh::TetMesh& mesh);

    /// The rows after ParticleCloud::remove, from its map old index -> new index. Throws
    /// std::logic_error if a row's node was removed.
    void remap(std::span<const index_t> old_to_new);
    /// The rows found again in `cloud`: its basal nodes in order, which must be the rows'
    /// nodes at the same positions. Throws std::logic_error if they are not.
    void reindex(const model::ParticleCloud& cloud);

    /// Current flow height of material m at row b, m.
    [[nodiscard]] real flow_height(index_t b, index_t m) const {
        return data_.flow_height[static_cast<std::size_t>(b * k_ + m)];
    }

    [[nodiscard]] EnvelopeState state() const;
    /// Continues from a checkpoint's state; throws std::invalid_argument if its arrays do not
    /// have the sizes of these rows and materials.
    void restore(const EnvelopeState& s);

    [[nodiscard]] const EnvelopeTimings& timings() const { return timings_; }

private:
    /// True if every row's node is still the basal node at the row's position.
    [[nodiscard]] bool rows_match(const model::ParticleCloud& cloud) const;
    /// The pieces of the columns inside the kept tets, grouped by row in tet order.
    void find_pieces(const model::ParticleCloud& cloud, const mesh::TetMesh& mesh);

    io::EnvelopeData data_;
    std::vector<index_t> node_; ///< row -> cloud index
    index_t k_ = 0;             ///< materials
    std::vector<char> water_;   ///< per material
    bool has_water_ = false;
    bool given_still_water_ = false;
    bool started_ = false;
    real epsilon_ = 0; ///< a column piece must end this far above its node

    // The rows in a 2D grid of cells of about h over their plan extent (fixed: basal nodes do
    // not move). Each kept tet looks up the rows under its xy bounding box.
    real grid_x0_ = 0, grid_y0_ = 0, grid_cell_ = 1;
    index_t grid_nx_ = 0, grid_ny_ = 0;
    std::vector<index_t> cell_start_; ///< CSR offsets, grid_nx_ * grid_ny_ + 1
    std::vector<index_t> cell_rows_;  ///< rows by cell

    /// A piece [lo, hi] of a row's column inside the kept tet `kept` (index into mesh.kept),
    /// with what the row needs of the tet: the materials of its moving nodes (invalid_index
    /// for its fixed nodes) and the largest |v|^2 among them.
    struct Piece {
        index_t row;
        index_t kept;
        real lo, hi;
        std::array<index_t, 4> material;
        real speed2;
    };
    std::vector<index_t> piece_start_; ///< CSR offsets by row, rows() + 1
    std::vector<Piece> pieces_;        ///< by row, in tet order within a row

    /// The rows' nodes (i, j) on the [gis] grid (data_.grid), if every row is on a node of it.
    void place_on_grid(const model::HeightField& grid);
    /// The rows in the cells of the lookup grid (grid_*, cell_start_, cell_rows_).
    void bin_rows();
    /// pieces_ and piece_start_ from the pieces found by each thread.
    void group_by_row(const std::vector<std::vector<Piece>>& found);

    EnvelopeTimings timings_;
};

/// Length of the vertical line through (x, y) inside the tet `tet` of `x` (positions), as the
/// interval [lo, hi]; false if the line misses it. A line exactly on a vertical face or edge
/// is moved an infinitesimal step (+dx, +dx^2 in y) off it, so tets that share the face count
/// it once. Exposed for the tests.
[[nodiscard]] bool vertical_chord(std::span<const Vec3> x, const Tet& tet, real qx, real qy,
                                  real& lo, real& hi);

} // namespace frana::sim
