// read_state: the state file's reader (layout in io/state_h5.hpp), which checks every object
// it reads and the content hash.
#include "io/state_h5.hpp"

#include <cstddef>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <hdf5.h>

#include "core/error.hpp"
#include "io/hdf5_reader.hpp"
#include "io/hdf5_support.hpp"
#include "io/state_h5_detail.hpp"

namespace frana::io {

namespace fs = std::filesystem;

namespace {

using h5::coefficients;
using h5::Handle;
using h5::QuietErrors;
using h5::Reader;
using h5::skip_hdf5_exit_cleanup;
using state_h5::bad_material;
using state_h5::content_hash;
using state_h5::format_name;

StateHeader read_header(const Reader& r, hid_t root) {
    if (!r.has_attribute(root, "format", "/") || r.string(root, "/", "format") != format_name)
        r.fail({}, "not a frana state file (no attribute format = \"frana-state\" on /)");
    const auto version = r.scalar<std::int32_t>(root, "/", "format_version");
    if (version != state_format_version)
        r.fail("format_version",
               fmt::format("{} is not supported by frana {}", version, frana::version_string),
               std::to_string(state_format_version));
    StateHeader h;
    h.case_name = r.string(root, "/", "case_name");
    h.frana_version = r.string(root, "/", "frana_version");
    h.case_hash = r.string(root, "/", "case_hash");
    h.crs_wkt = r.string(root, "/", "crs_wkt");
    r.attribute(root, "/", "origin", std::span<double>(h.origin));
    h.time = r.scalar<double>(root, "/", "time");
    h.step = r.scalar<std::int64_t>(root, "/", "step");
    h.dt = r.scalar<double>(root, "/", "dt");
    const Handle materials = r.dataset(root, "materials", "/materials");
    h.material_names = r.strings(materials.get(), "/materials");
    return h;
}

/// Opens /particles/NAME and checks that it has `rows` rows of `columns` (0: 1-D).
Handle particle_array(const Reader& r, hid_t group, const char* name, hsize_t rows,
                      hsize_t columns) {
    return r.dataset(group, name, std::string("/particles/") + name, rows,
                     columns == 0 ? h5::list : h5::table(columns),
                     fmt::format("/particles count {}", rows));
}

template <typename T>
std::vector<T> read_particle_array(const Reader& r, hid_t group, const char* name, hsize_t n) {
    const Handle dataset = particle_array(r, group, name, n, 0);
    std::vector<T> values(n);
    r.read(dataset.get(), std::span<T>(values), std::string("/particles/") + name);
    return values;
}

void read_vectors(const Reader& r, hid_t group, const char* name, std::span<Vec3> out) {
    const Handle dataset = particle_array(r, group, name, out.size(), 3);
    r.read(dataset.get(), coefficients(out), std::string("/particles/") + name);
}

model::ParticleCloud read_particles(const Reader& r, hid_t root, std::size_t n_materials) {
    const Handle group = r.group(root, "particles", "/particles");
    const hid_t g = group.get();
    const auto count = r.scalar<std::int64_t>(g, "/particles", "count");
    if (count < 0 || count > std::numeric_limits<index_t>::max())
        r.fail("/particles", fmt::format("count {} is out of range", count),
               fmt::format("0..{}", std::numeric_limits<index_t>::max()));
    const auto n = static_cast<hsize_t>(count);

    const auto pressure = read_particle_array<real>(r, g, "pressure", n);
    const auto material = read_particle_array<index_t>(r, g, "material", n);
    const auto flags = read_particle_array<model::Flags>(r, g, "flags", n);
    const auto volume = read_particle_array<real>(r, g, "volume", n);
    const auto boundary = read_particle_array<index_t>(r, g, "boundary", n);
    // Files written before sliding surfaces had no areas: every node then has none.
    const auto area = r.has_link(g, "area", "/particles/area")
                          ? read_particle_array<real>(r, g, "area", n)
                          : std::vector<real>(n, 0.0);
    // Files written before the solver extrapolated its start have no rates: zero.
    const auto pressure_rate = r.has_link(g, "pressure_rate", "/particles/pressure_rate")
                                   ? read_particle_array<real>(r, g, "pressure_rate", n)
                                   : std::vector<real>(n, 0.0);
    if (const std::string problem = bad_material(material, n_materials); !problem.empty())
        r.fail("/particles/material", problem);

    model::ParticleCloud cloud;
    cloud.reserve(static_cast<index_t>(n));
    for (std::size_t i = 0; i < n; ++i) {
        model::NodeInit node;
        node.pressure = pressure[i];
        node.material = material[i];
        node.volume = volume[i];
        node.boundary = boundary[i];
        node.area = area[i];
        node.pressure_rate = pressure_rate[i];
        cloud.add(node);
        cloud.flags()[i] = flags[i]; // add() drops the mesh-state bits; a state keeps them
    }
    read_vectors(r, g, "position", cloud.position());
    read_vectors(r, g, "velocity", cloud.velocity());
    read_vectors(r, g, "normal", cloud.normal());
    if (r.has_link(g, "acceleration", "/particles/acceleration"))
        read_vectors(r, g, "acceleration", cloud.acceleration());
    return cloud;
}

std::vector<SolverArray> read_solver(const Reader& r, hid_t root) {
    std::vector<SolverArray> arrays;
    if (!r.has_link(root, "solver", "/solver")) return arrays;
    const Handle group = r.group(root, "solver", "/solver");
    for (std::string& name : r.link_names(group.get(), "/solver")) {
        const std::string path = "/solver/" + name;
        const Handle dataset = r.dataset(group.get(), name.c_str(), path);
        const std::vector<hsize_t> dims = r.shape(H5Dget_space(dataset.get()), path);
        if (dims.empty()) r.fail(path, "is a scalar", "rows or rows x columns");
        SolverArray a;
        a.name = std::move(name);
        if (dims.size() == 2 && dims[1] > static_cast<hsize_t>(std::numeric_limits<index_t>::max()))
            r.fail(path, fmt::format("has {} columns", dims[1]));
        a.columns = dims.size() == 2 ? static_cast<index_t>(dims[1]) : 1;
        a.values.resize(dims[0] * static_cast<hsize_t>(a.columns));
        r.read(dataset.get(), std::span<real>(a.values), path);
        arrays.push_back(std::move(a));
    }
    return arrays;
}

std::vector<TextList> read_text(const Reader& r, hid_t root) {
    std::vector<TextList> lists;
    if (!r.has_link(root, "text", "/text")) return lists;
    const Handle group = r.group(root, "text", "/text");
    for (std::string& name : r.link_names(group.get(), "/text")) {
        const std::string path = "/text/" + name;
        const Handle dataset = r.dataset(group.get(), name.c_str(), path);
        lists.push_back({std::move(name), r.strings(dataset.get(), path)});
    }
    return lists;
}

} // namespace

State read_state(const fs::path& file) {
    skip_hdf5_exit_cleanup();
    const QuietErrors quiet;
    const Reader r(file.string());
    const Handle h5 = r.open_file(file, "a frana state file written by frana prepare or frana run");
    const Handle root = r.make(H5Gopen2(h5.get(), "/", H5P_DEFAULT), H5Gclose, "/");
    State state;
    state.header = read_header(r, root.get());
    state.cloud = read_particles(r, root.get(), state.header.material_names.size());
    state.solver = read_solver(r, root.get());
    state.text = read_text(r, root.get());
    if (r.has_attribute(root.get(), "content_hash", "/")) {
        const std::string stored = r.string(root.get(), "/", "content_hash");
        const std::string actual =
            content_hash(state.header, state.cloud, state.solver, state.text);
        if (stored != actual)
            r.fail("/", fmt::format("the data does not match its content_hash ({} stored, {} "
                                    "read): the file is corrupt",
                                    stored, actual));
    }
    return state;
}

} // namespace frana::io
