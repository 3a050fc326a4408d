#pragma once
// Materials of a case, by name. The constitutive laws that use these parameters live one per
// file beside this one; here is only what the case file declares.
#include <numbers>
#include <string>
#include <string_view>
#include <vector>

#include "core/types.hpp"

namespace frana::model {

enum class Rheology { newtonian, bingham, frictional };

[[nodiscard]] std::string_view to_string(Rheology r);

struct Material {
    std::string name;
    Rheology model = Rheology::newtonian;
    real density = 0;        ///< kg/m3
    real viscosity = 0;      ///< Pa s (dynamic; the Bingham plastic viscosity; the frictional mu)
    real yield_stress = 0;   ///< Pa (bingham)
    real friction_angle = 0; ///< degrees (frictional)
    /// frictional: multiplier of p tan(phi); sqrt(3) makes phi the Mohr-Coulomb angle in
    /// simple shear (model/frictional.hpp), 1 is the thesis' form
    real yield_alpha = std::numbers::sqrt3;
    /// Counts as water for the envelopes (wetted area, water surface, run-up): the case key
    /// `water`, or a material that a [[gis.reservoir]] fills.
    bool water = false;
};

/// The materials of a case; a material's id is its position here.
class MaterialTable {
public:
    /// Appends a material; its name must be new.
    index_t add(Material m);
    [[nodiscard]] index_t size() const { return static_cast<index_t>(materials_.size()); }
    [[nodiscard]] const Material& operator[](index_t id) const { return materials_[id]; }
    /// Marks a material as water or not (the case reader, for reservoir materials).
    void set_water(index_t id, bool water) {
        materials_.at(static_cast<std::size_t>(id)).water = water;
    }
    /// True if any material is water.
    [[nodiscard]] bool has_water() const;
    /// Id of the material with that name, or invalid_index.
    [[nodiscard]] index_t find(std::string_view name) const;
    /// Comma-separated names, for error messages.
    [[nodiscard]] std::string names() const;

    [[nodiscard]] auto begin() const { return materials_.begin(); }
    [[nodiscard]] auto end() const { return materials_.end(); }

private:
    std::vector<Material> materials_;
};

} // namespace frana::model
