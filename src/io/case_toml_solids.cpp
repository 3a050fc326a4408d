// [[material]], [[block]] and [[wall]] of the case file: what the bodies are made of, their
// shapes, and the solids around them.
#include "io/case_toml_sections.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <variant>

#include <fmt/format.h>

#include "model/seeding.hpp"

namespace frana::io::case_toml {

namespace {

/// Relative slack of the block-size check, so that a block of exactly 2 h whose corners carry
/// decimal round-off (0.12 - 0.1) still passes.
constexpr real size_roundoff = 1e-9;

/// A key of one rheology on a material of another is a mistake, not something to ignore.
void forbid(const Table& t, std::string_view k, std::string_view model, std::string_view owner) {
    if (t.has(k))
        t.fail(k, fmt::format("does not apply to a {} material", model),
               fmt::format("{} only with model = \"{}\"", k, owner));
}

model::Material read_material(const Table& t) {
    using model::Rheology;
    t.allow_only({"name", "model", "density", "viscosity", "yield_stress", "friction_angle",
                  "yield_alpha", "water"});
    model::Material m;
    m.name = t.required_name("name");
    const std::string model = t.required_choice("model", {"newtonian", "bingham", "frictional"});
    m.model = model == "bingham"      ? Rheology::bingham
              : model == "frictional" ? Rheology::frictional
                                      : Rheology::newtonian;
    m.density = t.required_number("density", positive);
    m.viscosity = t.required_number("viscosity", positive);
    if (m.model != Rheology::bingham) forbid(t, "yield_stress", model, "bingham");
    if (m.model != Rheology::frictional) {
        forbid(t, "friction_angle", model, "frictional");
        forbid(t, "yield_alpha", model, "frictional");
    }
    if (m.model == Rheology::bingham)
        m.yield_stress = t.required_number("yield_stress", non_negative);
    if (m.model == Rheology::frictional) {
        m.friction_angle = t.required_number("friction_angle",
                                             {.lo = 0, .hi = 90, .lo_open = true, .hi_open = true});
        t.read("yield_alpha", positive, m.yield_alpha);
    }
    t.read("water", m.water);
    return m;
}

model::Box read_box(const Table& t, std::string_view k) {
    const auto c = t.reader().corners<3>(*t.get(k), t.key(k));
    return {c[0], c[1]};
}

/// A nonzero vector, normalised.
Vec3 read_direction(const Table& t, std::string_view k) {
    const Vec3 v = t.required_vec3(k);
    const real norm = v.norm();
    if (!(norm > 0) || !std::isfinite(norm))
        t.fail(k, "is not a usable direction", "a nonzero vector");
    return v / norm;
}

model::Cylinder read_cylinder(const Table& t) {
    t.allow_only({"base", "axis", "radius", "height"});
    model::Cylinder c;
    c.base = t.required_vec3("base");
    c.axis = read_direction(t, "axis");
    c.radius = t.required_number("radius", positive);
    c.height = t.required_number("height", positive);
    return c;
}

model::Sphere read_sphere(const Table& t) {
    t.allow_only({"centre", "center", "radius"});
    if (t.has("centre") && t.has("center"))
        t.fail("center", "given together with centre", "one of centre, center");
    model::Sphere s;
    s.centre = t.required_vec3(t.has("center") ? "center" : "centre");
    s.radius = t.required_number("radius", positive);
    return s;
}

/// layer = {plane = {point, normal}, extent = [[a0, b0], [a1, b1]], thickness = t}: the plane
/// and extent as for a plane wall or sliding surface.
model::Layer read_layer(const Table& t) {
    t.allow_only({"plane", "extent", "thickness"});
    const model::PlaneWall plane = read_plane(t);
    model::Layer l;
    l.point = plane.point;
    l.normal = plane.normal;
    l.lo = plane.lo;
    l.hi = plane.hi;
    l.thickness = t.required_number("thickness", positive);
    return l;
}

model::Shape read_shape(const Table& t) {
    const std::string_view shape = t.one_of({"box", "cylinder", "sphere", "layer"}, "shape");
    if (shape == "box") return read_box(t, "box");
    if (shape == "cylinder") return read_cylinder(t.sub("cylinder"));
    if (shape == "layer") return read_layer(t.sub("layer"));
    return read_sphere(t.sub("sphere"));
}

/// A mesh wall's file: a relative path is taken from the case file's folder.
model::MeshWall read_mesh_wall(const Table& t, const std::filesystem::path& folder) {
    for (std::string_view k : {"open_top", "extent"})
        if (t.has(k))
            t.fail(k, "does not apply to a mesh wall",
                   k == "open_top" ? "open_top only with box" : "extent only with plane");
    return read_mesh(t, folder);
}

real smallest_dimension(const model::Shape& shape) {
    struct Visitor {
        real operator()(const model::Box& b) const { return (b.hi - b.lo).minCoeff(); }
        real operator()(const model::Cylinder& c) const { return std::min(2 * c.radius, c.height); }
        real operator()(const model::Sphere& s) const { return 2 * s.radius; }
        real operator()(const model::Layer& l) const { // its thickness is checked on its own
            return std::min(l.hi[0] - l.lo[0], l.hi[1] - l.lo[1]);
        }
    };
    return std::visit(Visitor{}, shape);
}

} // namespace

model::MaterialTable read_materials(const Table& top) {
    const std::vector<Table> entries = top.entries("material");
    if (entries.empty()) top.fail("material", "no material declared", "at least one [[material]]");
    model::MaterialTable materials;
    for (const Table& t : entries) {
        model::Material m = read_material(t);
        if (materials.find(m.name) != invalid_index)
            t.fail("name", fmt::format("material \"{}\" is declared twice", m.name),
                   "a unique name");
        materials.add(std::move(m));
    }
    return materials;
}

model::PlaneWall read_plane(const Table& t) {
    const Table plane = t.sub("plane");
    plane.allow_only({"point", "normal"});
    model::PlaneWall p;
    p.point = plane.required_vec3("point");
    p.normal = read_direction(plane, "normal");
    const auto extent = t.reader().corners<2>(
        t.required("extent", "[[a0, b0], [a1, b1]] for a plane"), t.key("extent"));
    p.lo = {extent[0][0], extent[0][1]};
    p.hi = {extent[1][0], extent[1][1]};
    return p;
}

model::Block read_block(const Table& t, const model::MaterialTable& materials) {
    t.allow_only({"material", "box", "cylinder", "sphere", "layer", "velocity", "lattice", "jitter",
                  "seed"});
    model::Block b;
    const std::string name = t.required_name("material");
    b.material = materials.find(name);
    if (b.material == invalid_index)
        t.fail("material", fmt::format("unknown material \"{}\"", name),
               "one of the declared materials: " + materials.names());
    b.shape = read_shape(t);
    t.read("velocity", b.velocity);
    if (const auto* n = t.get("lattice"))
        b.lattice = t.reader().choice(*n, t.key("lattice"), {"cubic", "jittered"}) == "cubic"
                        ? model::Lattice::cubic
                        : model::Lattice::jittered;
    t.read("jitter", {.lo = 0, .hi = 0.45}, b.jitter);
    t.read("seed", 0, std::numeric_limits<std::int64_t>::max(), b.seed);
    return b;
}

model::Wall read_wall(const Table& t, const std::filesystem::path& folder) {
    t.allow_only({"box", "plane", "mesh", "open_top", "extent", "slip", "velocity"});
    const std::string_view geometry = t.one_of({"box", "plane", "mesh"}, "geometry");
    model::Wall w;
    if (geometry == "box") {
        if (t.has("extent"))
            t.fail("extent", "does not apply to a box wall", "extent only with plane");
        model::BoxWall box{read_box(t, "box")};
        t.read("open_top", box.open_top);
        w.geometry = box;
    } else if (geometry == "plane") {
        if (t.has("open_top"))
            t.fail("open_top", "does not apply to a plane wall", "open_top only with box");
        w.geometry = read_plane(t);
    } else {
        w.geometry = read_mesh_wall(t, folder);
    }
    t.read("slip", w.slip);
    t.read("velocity", w.velocity);
    if (w.slip && w.velocity != Vec3::Zero())
        t.fail("slip",
               "a free-slip wall cannot carry a velocity (its nodes take the flow's "
               "tangential velocity)",
               "slip = false for a moving wall, or no velocity");
    return w;
}

/// Seeding needs at least 2 intervals of the spacing across every block, except through a
/// layer's thickness: a layer is a bed one node layer thick or more, and its top nodes must
/// clear the nodes of the surface it lies on (model::seeding_clearance).
void check_block_sizes(const Reader& reader, const model::CaseSpec& spec) {
    const real h = spec.numerics.spacing;
    for (std::size_t i = 0; i < spec.blocks.size(); ++i) {
        if (const auto* l = std::get_if<model::Layer>(&spec.blocks[i].shape))
            if (!(l->thickness > model::seeding_clearance * h))
                reader.fail(fmt::format("block[{}].layer.thickness", i + 1),
                            fmt::format("{} m is not above half the spacing, {} m: the layer "
                                        "would have no node layer above the plane it lies on",
                                        l->thickness, model::seeding_clearance * h),
                            fmt::format("a thickness > {} m, or a smaller numerics.spacing",
                                        model::seeding_clearance * h));
        const real d = smallest_dimension(spec.blocks[i].shape);
        if (d < 2 * h * (1 - size_roundoff))
            reader.fail(
                fmt::format("block[{}]", i + 1),
                fmt::format("smallest dimension {} m is smaller than spacing * 2 = {} m", d, 2 * h),
                fmt::format("at least 2 intervals of numerics.spacing = {} m", h));
    }
}

} // namespace frana::io::case_toml
