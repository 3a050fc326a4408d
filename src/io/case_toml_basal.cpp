// [[basal]] of the case file: the sliding surfaces and their slip laws.
#include "io/case_toml_sections.hpp"

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include <fmt/format.h>

namespace frana::io::case_toml {

namespace {

/// Loops of rim edges of a surface (edges on one triangle only), or -1 if the rim is not made of
/// simple loops (a vertex on more than two rim edges: two pieces touching at a point).
index_t rim_loops(const model::TriangleSurface& s) {
    std::vector<std::vector<index_t>> at(s.vertices().size()); // rim edges at each vertex
    std::vector<index_t> rim;
    for (index_t e = 0; e < static_cast<index_t>(s.edges().size()); ++e) {
        const auto& edge = s.edges()[static_cast<std::size_t>(e)];
        if (!edge.on_rim()) continue;
        rim.push_back(e);
        for (index_t v : edge.vertex) at[static_cast<std::size_t>(v)].push_back(e);
    }
    for (const auto& edges : at)
        if (!edges.empty() && edges.size() != 2) return -1;
    std::vector<char> seen(s.edges().size(), 0);
    index_t loops = 0;
    for (index_t start : rim) {
        if (seen[static_cast<std::size_t>(start)]) continue;
        ++loops;
        std::vector<index_t> stack{start};
        seen[static_cast<std::size_t>(start)] = 1;
        while (!stack.empty()) {
            const index_t e = stack.back();
            stack.pop_back();
            for (index_t v : s.edges()[static_cast<std::size_t>(e)].vertex)
                for (index_t f : at[static_cast<std::size_t>(v)])
                    if (!seen[static_cast<std::size_t>(f)]) {
                        seen[static_cast<std::size_t>(f)] = 1;
                        stack.push_back(f);
                    }
        }
    }
    return loops;
}

/// A sliding surface from a mesh file must be a topological disc, oriented with its normals
/// to the flow (against gravity on the whole).
model::MeshWall read_basal_mesh(const Table& t, const model::CaseSpec& spec,
                                const std::filesystem::path& folder) {
    model::MeshWall w = read_mesh(t, folder);
    const model::TriangleSurface& s = *w.surface;
    const std::string disc = "one connected surface whose rim is a single closed loop (a "
                             "topological disc: no holes, not closed)";
    const index_t loops = rim_loops(s);
    if (s.components() != 1 || loops != 1)
        t.fail("mesh",
               loops < 0 ? fmt::format("{}: {} component(s) whose rim is not a set of simple "
                                       "loops (pieces touching at a vertex)",
                                       w.file.string(), s.components())
                         : fmt::format("{}: {} component(s) with {} rim loop(s)", w.file.string(),
                                       s.components(), loops),
               disc);
    // V - E + F = 1 on a disc; one rim loop on a surface with handles gives less.
    std::vector<char> used(s.vertices().size(), 0);
    for (const auto& tri : s.triangles())
        for (index_t v : tri) used[static_cast<std::size_t>(v)] = 1;
    const auto vertices = static_cast<std::int64_t>(std::count(used.begin(), used.end(), 1));
    const std::int64_t euler = vertices - static_cast<std::int64_t>(s.edges().size()) + s.size();
    if (euler != 1)
        t.fail("mesh",
               fmt::format("{}: one rim loop but Euler characteristic {} (the surface has "
                           "handles)",
                           w.file.string(), euler),
               disc);
    Vec3 mean = Vec3::Zero(); // area-weighted: the sum of the triangles' area vectors
    const auto& x = s.vertices();
    for (const auto& tri : s.triangles()) {
        const Vec3& a = x[static_cast<std::size_t>(tri[0])];
        mean += 0.5 * (x[static_cast<std::size_t>(tri[1])] - a)
                          .cross(x[static_cast<std::size_t>(tri[2])] - a);
    }
    if (mean.dot(spec.gravity) > 0)
        t.fail("mesh",
               fmt::format("{}: the area-weighted mean normal {} points along gravity",
                           w.file.string(), vec_text(mean.normalized())),
               "normals pointing away from the solid, to the flow: reverse the triangles' "
               "orientation");
    return w;
}

/// slip = [{material, h_slip, friction_angle}, ...]: at most one law per material, and one for
/// every material of the case where the surface has a geometry of its own.
std::vector<model::SlipLaw> read_slip_laws(const Table& t, const model::CaseSpec& spec,
                                           bool every_material) {
    std::vector<model::SlipLaw> laws;
    const std::vector<Table> entries = t.entries("slip");
    for (std::size_t k = 0; k < entries.size(); ++k) {
        const Table& s = entries[k];
        s.allow_only({"material", "h_slip", "friction_angle"});
        model::SlipLaw law;
        law.material = read_material_name(s, spec.materials);
        for (std::size_t j = 0; j < laws.size(); ++j)
            if (laws[j].material == law.material)
                s.fail("material",
                       fmt::format("material \"{}\" has a law already ({}.slip[{}])",
                                   spec.materials[law.material].name, t.path(), j + 1),
                       "one law per material");
        law.h_slip = s.required_number("h_slip", non_negative);
        law.friction_angle =
            s.required_number("friction_angle", {.lo = 0, .hi = 90, .hi_open = true});
        laws.push_back(law);
    }
    if (!every_material) return laws;
    for (index_t m = 0; m < spec.materials.size(); ++m)
        if (std::none_of(laws.begin(), laws.end(),
                         [&](const model::SlipLaw& l) { return l.material == m; }))
            t.fail("slip", fmt::format("no law for material \"{}\"", spec.materials[m].name),
                   fmt::format("a law {{material, h_slip, friction_angle}} for every material; "
                               "no-slip is {{material = \"{}\", h_slip = 0, friction_angle = 0}}",
                               spec.materials[m].name));
    return laws;
}

} // namespace

model::SlidingSurface read_basal(const Table& t, const model::CaseSpec& spec, std::size_t number,
                                 const std::filesystem::path& folder) {
    if (t.has("dem"))
        t.fail("dem", "a DEM becomes a sliding surface through the [gis] section",
               "surface = \"gis\" with a [gis] section that names the DEM");
    t.allow_only({"plane", "extent", "mesh", "surface", "slip"});
    model::SlidingSurface b;
    b.name = fmt::format("basal[{}]", number);
    const std::string_view geometry = t.one_of({"plane", "mesh", "surface"}, "geometry");
    if (geometry != "plane" && t.has("extent"))
        t.fail("extent", fmt::format("does not apply to a {} surface", geometry),
               "extent only with plane");
    if (geometry == "plane") {
        const model::PlaneWall plane = read_plane(t);
        if (plane.normal.dot(spec.gravity) > 0)
            t.sub("plane").fail(
                "normal", fmt::format("{} points along gravity", vec_text(plane.normal)),
                "the normal pointing away from the solid, to the flow: reverse the normal");
        b.geometry = plane;
    } else if (geometry == "mesh") {
        b.geometry = read_basal_mesh(t, spec, folder);
    } else {
        (void)t.required_choice("surface", {"gis"});
        if (!spec.gis) t.fail("surface", "\"gis\" needs a [gis] section", "a [gis] section");
        b.geometry = model::GisSurface{};
    }
    // The [gis] surface takes the laws it is given: a [gis] case names them for the released
    // bodies, not necessarily for a reservoir's water.
    b.slip = read_slip_laws(t, spec, geometry != "surface");
    return b;
}

} // namespace frana::io::case_toml
