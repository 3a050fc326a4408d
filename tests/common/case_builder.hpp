#pragma once
// Small cases for the tests, two ways:
// - CaseBuilder: a model::CaseSpec built in code (no case file), as the seeding, meshing and
//   solver tests need it: the spacing, then materials, blocks, walls and sliding surfaces added
//   in the order the case file would list them; everything else keeps CaseSpec's defaults.
// - CaseText: the text of a case file section by section, for the tests of the case reader: a
//   small valid case (a 0.1 m box of water at h = 0.01 m) whose sections a test replaces or
//   extends, with designated initializers (CaseText{.numerics = "...", .walls = "..."}) or by
//   assigning a member.
#include <string>
#include <utility>

#include "model/CaseSpec.hpp"

namespace frana::test {

class CaseBuilder {
public:
    explicit CaseBuilder(real spacing) { spec_.numerics.spacing = spacing; }

    /// Appends a material; its id is the number of materials added before it.
    CaseBuilder& material(model::Material m) {
        spec_.materials.add(std::move(m));
        return *this;
    }
    /// Appends a block of `material` filling the box [lo, hi] on `lattice` (jitter, seed:
    /// Block's defaults).
    CaseBuilder& box(const Vec3& lo, const Vec3& hi, model::Lattice lattice, index_t material = 0) {
        model::Block b;
        b.material = material;
        b.shape = model::Box{lo, hi};
        b.lattice = lattice;
        return block(std::move(b));
    }
    CaseBuilder& block(model::Block b) {
        spec_.blocks.push_back(std::move(b));
        return *this;
    }
    /// Appends a box wall [lo, hi]: a tank, open at the top unless `open_top` is false.
    CaseBuilder& tank(const Vec3& lo, const Vec3& hi, bool open_top = true) {
        model::Wall w;
        w.geometry = model::BoxWall{model::Box{lo, hi}, open_top};
        return wall(std::move(w));
    }
    /// Appends a plane wall (a floor, a side).
    CaseBuilder& plane(const model::PlaneWall& p) {
        model::Wall w;
        w.geometry = p;
        return wall(std::move(w));
    }
    CaseBuilder& wall(model::Wall w) {
        spec_.walls.push_back(std::move(w));
        return *this;
    }
    CaseBuilder& basal(model::SlidingSurface s) {
        spec_.basal.push_back(std::move(s));
        return *this;
    }

    [[nodiscard]] model::CaseSpec spec() const& { return spec_; }
    [[nodiscard]] model::CaseSpec spec() && { return std::move(spec_); }

private:
    model::CaseSpec spec_;
};

/// The text of a case file by sections; each member is the body of its section (keys and
/// values, each line ending in '\n'), the array tables ([[material]], [[block]], [[wall]])
/// with their headers. An empty [time], [output] or [numerics] is left out.
struct CaseText {
    /// The newtonian water of most cases.
    static inline const std::string water =
        "[[material]]\nname = \"water\"\nmodel = \"newtonian\"\n"
        "density = 1000\nviscosity = 1e-3\n";
    /// The frictional rock of the [gis] cases.
    static inline const std::string rock = "[[material]]\nname = \"rock\"\nmodel = \"frictional\"\n"
                                           "density = 2500\nviscosity = 1\nfriction_angle = 30\n";

    std::string top{}; ///< before [case]: gravity, unknown top-level keys
    std::string info = "name = \"test\"\n";
    std::string time{};
    std::string output{};
    std::string numerics = "spacing = 0.01\n";
    std::string materials = water;
    std::string blocks = "[[block]]\nmaterial = \"water\"\nbox = [[0, 0, 0], [0.1, 0.1, 0.1]]\n";
    std::string walls{};
    std::string tail{}; ///< after the walls: [[probe]], [[basal]], [resolution], [gis]

    [[nodiscard]] std::string text() const {
        std::string t = top + "[case]\n" + info;
        if (!time.empty()) t += "[time]\n" + time;
        if (!output.empty()) t += "[output]\n" + output;
        if (!numerics.empty()) t += "[numerics]\n" + numerics;
        return t + materials + blocks + walls + tail;
    }
};

} // namespace frana::test
