#pragma once
// The particle store: every node of a run (moving particles, wall nodes, basal nodes) as a
// structure of arrays. Each array has one entry per node; adding and removing nodes goes through
// this class so that all arrays stay the same length and in the same order.
#include <span>
#include <vector>

#include "core/types.hpp"
#include "model/flags.hpp"

namespace frana::model {

/// What a new node starts with. Fields not given default to a moving particle at rest.
struct NodeInit {
    Vec3 position = Vec3::Zero();
    Vec3 velocity = Vec3::Zero();
    real pressure = 0;
    index_t material = invalid_index; ///< material id; invalid for wall nodes
    Flags flags = 0;            ///< kind flags (wall/basal); mesh-state flags are the mesher's
    real volume = 0;            ///< nodal (tributary) volume, m3
    Vec3 normal = Vec3::Zero(); ///< outward unit normal of the solid, for wall/basal nodes
    index_t boundary = invalid_index; ///< 0-based wall / basal surface id, for wall/basal nodes
    real area = 0; ///< tributary area on its surface, m2, for basal nodes (0 for the others)
    /// Rates of change over the last step, (v^n - v^n-1)/dt and (p^n - p^n-1)/dt. The solver
    /// starts its Picard iterations from v^n + dt a^n; the pressure rate is a record of the
    /// step (state files keep it), not a start. Zero for a node not yet solved.
    Vec3 acceleration = Vec3::Zero();
    real pressure_rate = 0;
};

class ParticleCloud {
public:
    [[nodiscard]] index_t size() const { return static_cast<index_t>(position_.size()); }
    [[nodiscard]] bool empty() const { return position_.empty(); }

    void reserve(index_t n);
    /// Appends one node and returns its index.
    index_t add(const NodeInit& node);
    /// Removes every node i with remove[i] != 0, keeping the order of the others.
    /// Returns the map old index -> new index (invalid_index for removed nodes).
    std::vector<index_t> remove(std::span<const char> remove);

    // Views of the arrays. Sizes are fixed by the cloud; values may be changed freely.
    std::span<Vec3> position() { return position_; }
    std::span<const Vec3> position() const { return position_; }
    std::span<Vec3> velocity() { return velocity_; }
    std::span<const Vec3> velocity() const { return velocity_; }
    std::span<real> pressure() { return pressure_; }
    std::span<const real> pressure() const { return pressure_; }
    std::span<index_t> material() { return material_; }
    std::span<const index_t> material() const { return material_; }
    std::span<Flags> flags() { return flags_; }
    std::span<const Flags> flags() const { return flags_; }
    std::span<real> volume() { return volume_; }
    std::span<const real> volume() const { return volume_; }
    std::span<Vec3> normal() { return normal_; }
    std::span<const Vec3> normal() const { return normal_; }
    std::span<const index_t> boundary() const { return boundary_; }
    std::span<real> area() { return area_; }
    std::span<const real> area() const { return area_; }
    std::span<Vec3> acceleration() { return acceleration_; }
    std::span<const Vec3> acceleration() const { return acceleration_; }
    std::span<real> pressure_rate() { return pressure_rate_; }
    std::span<const real> pressure_rate() const { return pressure_rate_; }

    [[nodiscard]] bool is_fixed(index_t i) const { return model::is_fixed(flags_[i]); }
    [[nodiscard]] bool has(index_t i, NodeFlag f) const { return model::has(flags_[i], f); }
    void set(index_t i, NodeFlag f, bool on) {
        flags_[i] = on ? static_cast<Flags>(flags_[i] | f) : static_cast<Flags>(flags_[i] & ~f);
    }
    /// Number of nodes that have flag f.
    [[nodiscard]] index_t count(NodeFlag f) const;
    /// Number of moving (non-fixed) nodes.
    [[nodiscard]] index_t count_moving() const;

private:
    std::vector<Vec3> position_;
    std::vector<Vec3> velocity_;
    std::vector<real> pressure_;
    std::vector<index_t> material_;
    std::vector<Flags> flags_;
    std::vector<real> volume_;
    std::vector<Vec3> normal_;
    std::vector<index_t> boundary_;
    std::vector<real> area_;
    std::vector<Vec3> acceleration_;
    std::vector<real> pressure_rate_;

    /// Applies f to every array: the one place that lists them all.
    template <typename F>
    void for_each_array(F&& f) {
        f(position_);
        f(velocity_);
        f(pressure_);
        f(material_);
        f(flags_);
        f(volume_);
        f(normal_);
        f(boundary_);
        f(area_);
        f(acceleration_);
        f(pressure_rate_);
    }
};

} // namespace frana::model
