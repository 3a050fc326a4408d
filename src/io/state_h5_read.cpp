// read_state: the state file's reader (layout in io/state_h5.hpp), which checks every object
// it reads and the content hash.
#include "io/state_h5.hpp"

#include <algorithm>
#include <cstddef>
#include <functional>
#include <limits>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <hdf5.h>

#include "core/error.hpp"
#include "io/hdf5_support.hpp"
#include "io/state_h5_detail.hpp"

namespace frana::io {

namespace fs = std::filesystem;

namespace {

using h5::file_access;
using h5::H5Type;
using h5::Handle;
using h5::hdf5_reason;
using h5::QuietErrors;
using h5::skip_hdf5_exit_cleanup;
using state_h5::bad_material;
using state_h5::coefficients;
using state_h5::content_hash;
using state_h5::format_name;

/// Aborts a read instead of clamping when a stored integer does not fit the memory type.
H5T_conv_ret_t refuse_out_of_range(H5T_conv_except_t, hid_t, hid_t, void*, void*, void*) {
    return H5T_CONV_ABORT;
}

/// Opens and reads HDF5 objects of one file, turning every failure or surprise into InputError
/// "FILE: OBJECT: PROBLEM".
class Reader {
public:
    explicit Reader(std::string file) : file_(std::move(file)) {}

    [[noreturn]] void fail(const std::string& object, const std::string& problem,
                           const std::string& valid = {}) const {
        throw_input_error(file_, object, problem, valid);
    }
    [[noreturn]] void fail_hdf5(const std::string& object) const {
        fail(object, fmt::format("cannot read ({})", hdf5_reason()));
    }
    void check(herr_t status, const std::string& object) const {
        if (status < 0) fail_hdf5(object);
    }
    [[nodiscard]] Handle make(hid_t id, Handle::Closer close, const std::string& object) const {
        if (id < 0) fail_hdf5(object);
        return {id, close};
    }

    [[nodiscard]] bool has_link(hid_t loc, const char* name, const std::string& object) const {
        const htri_t exists = H5Lexists(loc, name, H5P_DEFAULT);
        if (exists < 0) fail_hdf5(object);
        return exists > 0;
    }
    [[nodiscard]] Handle group(hid_t loc, const char* name, const std::string& path) const {
        if (!has_link(loc, name, path)) fail(path, "missing group");
        return make(H5Gopen2(loc, name, H5P_DEFAULT), H5Gclose, path);
    }
    [[nodiscard]] Handle dataset(hid_t loc, const char* name, const std::string& path) const {
        if (!has_link(loc, name, path)) fail(path, "missing dataset");
        return make(H5Dopen2(loc, name, H5P_DEFAULT), H5Dclose, path);
    }
    [[nodiscard]] Handle attribute(hid_t loc, const std::string& object, const char* name) const {
        const std::string what = object + " attribute " + name;
        const htri_t exists = H5Aexists(loc, name);
        if (exists < 0) fail_hdf5(what);
        if (exists == 0) fail(object, fmt::format("missing attribute {}", name));
        return make(H5Aopen(loc, name, H5P_DEFAULT), H5Aclose, what);
    }

    /// The dimensions of a dataset's or attribute's dataspace (rank 0 for a scalar).
    [[nodiscard]] std::vector<hsize_t> shape(hid_t space_id, const std::string& object) const {
        Handle space(space_id, H5Sclose);
        if (space.get() < 0) fail_hdf5(object);
        const int rank = H5Sget_simple_extent_ndims(space.get());
        if (rank < 0) fail_hdf5(object);
        if (rank > 2) fail(object, fmt::format("has {} dimensions", rank), "1 or 2");
        std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
        if (rank > 0 && H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr) < 0)
            fail_hdf5(object);
        return dims;
    }

    /// Fails unless the stored type of `object` (a type id, closed here) is of class `expected`.
    void check_class(hid_t type_id, H5T_class_t expected, const std::string& object) const {
        Handle type(type_id, H5Tclose);
        if (type.get() < 0) fail_hdf5(object);
        const H5T_class_t actual = H5Tget_class(type.get());
        if (actual != expected)
            fail(object, "has the wrong type",
                 expected == H5T_FLOAT     ? "floating-point numbers"
                 : expected == H5T_INTEGER ? "integers"
                                           : "strings");
    }

    /// Reads every value of a dataset of T into `out` (whose size the caller has checked).
    template <typename T>
    void read(hid_t dataset, std::span<T> out, const std::string& path) const {
        check_class(H5Dget_type(dataset), H5Type<T>::type_class, path);
        if (out.empty()) return;
        Handle dxpl = make(H5Pcreate(H5P_DATASET_XFER), H5Pclose, path);
        check(H5Pset_type_conv_cb(dxpl.get(), refuse_out_of_range, nullptr), path);
        check(H5Dread(dataset, H5Type<T>::memory(), H5S_ALL, H5S_ALL, dxpl.get(), out.data()),
              path);
    }

    /// A numeric attribute of `count` values (1: scalar).
    template <typename T>
    void attribute(hid_t loc, const std::string& object, const char* name, std::span<T> out) const {
        Handle attr = attribute(loc, object, name);
        const std::string what = object + " attribute " + name;
        check_class(H5Aget_type(attr.get()), H5Type<T>::type_class, what);
        const std::vector<hsize_t> dims = shape(H5Aget_space(attr.get()), what);
        const hsize_t count = dims.empty() ? 1 : dims[0];
        if (dims.size() > 1 || count != out.size())
            fail(object, fmt::format("attribute {} has the wrong size", name),
                 fmt::format("{} value{}", out.size(), out.size() == 1 ? "" : "s"));
        check(H5Aread(attr.get(), H5Type<T>::memory(), out.data()), what);
    }
    template <typename T>
    [[nodiscard]] T scalar(hid_t loc, const std::string& object, const char* name) const {
        T value{};
        attribute(loc, object, name, std::span<T>(&value, 1));
        return value;
    }

    [[nodiscard]] std::string string(hid_t loc, const std::string& object, const char* name) const {
        Handle attr = attribute(loc, object, name);
        const std::string what = object + " attribute " + name;
        const std::vector<hsize_t> dims = shape(H5Aget_space(attr.get()), what);
        if (!(dims.empty() || (dims.size() == 1 && dims[0] == 1)))
            fail(object, fmt::format("attribute {} is not a single string", name));
        Handle type = make(H5Aget_type(attr.get()), H5Tclose, what);
        std::vector<std::string> s = strings(type.get(), 1, what, [&](hid_t memory, void* buf) {
            return H5Aread(attr.get(), memory, buf);
        });
        return std::move(s.front());
    }

    [[nodiscard]] std::vector<std::string> strings(hid_t dataset, const std::string& path) const {
        const std::vector<hsize_t> dims = shape(H5Dget_space(dataset), path);
        if (dims.size() != 1) fail(path, "is not a list of strings");
        Handle type = make(H5Dget_type(dataset), H5Tclose, path);
        return strings(type.get(), dims[0], path, [&](hid_t memory, void* buf) {
            return H5Dread(dataset, memory, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf);
        });
    }

private:
    using RawRead = std::function<herr_t(hid_t memory_type, void* buffer)>;

    /// Decodes `count` stored strings of type `type`, fixed- or variable-length.
    std::vector<std::string> strings(hid_t type, hsize_t count, const std::string& object,
                                     const RawRead& raw) const {
        if (H5Tget_class(type) != H5T_STRING) fail(object, "has the wrong type", "strings");
        std::vector<std::string> out(count);
        if (count == 0) return out;
        const htri_t variable = H5Tis_variable_str(type);
        if (variable < 0) fail_hdf5(object);
        if (variable > 0) {
            Handle memory = make(H5Tcopy(H5T_C_S1), H5Tclose, object);
            check(H5Tset_size(memory.get(), H5T_VARIABLE), object);
            std::vector<char*> pointers(count, nullptr);
            check(raw(memory.get(), pointers.data()), object);
            for (std::size_t i = 0; i < count; ++i) {
                if (pointers[i] != nullptr) out[i] = pointers[i];
                H5free_memory(pointers[i]);
            }
            return out;
        }
        const std::size_t size = H5Tget_size(type);
        if (size == 0) fail_hdf5(object);
        const H5T_str_t pad = H5Tget_strpad(type);
        std::string packed(size * count, '\0');
        check(raw(type, packed.data()), object);
        for (std::size_t i = 0; i < count; ++i) {
            std::string s = packed.substr(i * size, size);
            if (pad == H5T_STR_NULLTERM) s.resize(std::min(s.find('\0'), s.size()));
            const char fill = pad == H5T_STR_SPACEPAD ? ' ' : '\0';
            if (pad != H5T_STR_NULLTERM) s.erase(s.find_last_not_of(fill) + 1);
            out[i] = std::move(s);
        }
        return out;
    }

    std::string file_;
};

Handle open_file(const Reader& r, const fs::path& file) {
    std::error_code ec;
    if (!fs::is_regular_file(file, ec))
        r.fail({}, fs::exists(file, ec) ? "not a regular file" : "no such file",
               "a frana state file written by frana prepare or frana run");
    const htri_t is_hdf5 = H5Fis_hdf5(file.c_str());
    if (is_hdf5 < 0) r.fail_hdf5({});
    if (is_hdf5 == 0)
        r.fail({}, "not an HDF5 file", "a frana state file written by frana prepare or frana run");
    const Handle fapl = r.make(file_access(), H5Pclose, {});
    return r.make(H5Fopen(file.c_str(), H5F_ACC_RDONLY, fapl.get()), H5Fclose, {});
}

StateHeader read_header(const Reader& r, hid_t root) {
    const htri_t has_format = H5Aexists(root, "format");
    if (has_format < 0) r.fail_hdf5("/");
    if (has_format == 0 || r.string(root, "/", "format") != format_name)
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
    const std::string path = std::string("/particles/") + name;
    Handle dataset = r.dataset(group, name, path);
    const std::vector<hsize_t> dims = r.shape(H5Dget_space(dataset.get()), path);
    const bool ok = columns == 0 ? dims.size() == 1 && dims[0] == rows
                                 : dims.size() == 2 && dims[0] == rows && dims[1] == columns;
    if (!ok) {
        std::string actual = dims.empty() ? "a scalar" : std::to_string(dims[0]);
        if (dims.size() == 2) actual += fmt::format(" x {}", dims[1]);
        r.fail(path,
               fmt::format("has shape {}, inconsistent with /particles count {}", actual, rows),
               columns == 0 ? std::to_string(rows) : fmt::format("{} x {}", rows, columns));
    }
    return dataset;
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
    H5G_info_t info;
    r.check(H5Gget_info(group.get(), &info), "/solver");
    for (hsize_t i = 0; i < info.nlinks; ++i) {
        const ssize_t length = H5Lget_name_by_idx(group.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i,
                                                  nullptr, 0, H5P_DEFAULT);
        if (length < 0) r.fail_hdf5("/solver");
        std::string name(static_cast<std::size_t>(length) + 1, '\0');
        if (H5Lget_name_by_idx(group.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(),
                               name.size(), H5P_DEFAULT) < 0)
            r.fail_hdf5("/solver");
        name.resize(static_cast<std::size_t>(length));

        const std::string path = "/solver/" + name;
        const Handle dataset = r.dataset(group.get(), name.c_str(), path);
        const std::vector<hsize_t> dims = r.shape(H5Dget_space(dataset.get()), path);
        if (dims.empty()) r.fail(path, "is a scalar", "rows or rows x columns");
        SolverArray a;
        a.name = name;
        if (dims.size() == 2 && dims[1] > static_cast<hsize_t>(std::numeric_limits<index_t>::max()))
            r.fail(path, fmt::format("has {} columns", dims[1]));
        a.columns = dims.size() == 2 ? static_cast<index_t>(dims[1]) : 1;
        a.values.resize(dims[0] * static_cast<hsize_t>(a.columns));
        r.read(dataset.get(), std::span<real>(a.values), path);
        arrays.push_back(std::move(a));
    }
    return arrays;
}

/// The names of the links in `group` in name order.
std::vector<std::string> link_names(const Reader& r, hid_t group, const std::string& path) {
    H5G_info_t info;
    r.check(H5Gget_info(group, &info), path);
    std::vector<std::string> names;
    for (hsize_t i = 0; i < info.nlinks; ++i) {
        const ssize_t length =
            H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
        if (length < 0) r.fail_hdf5(path);
        std::string name(static_cast<std::size_t>(length) + 1, '\0');
        if (H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(), name.size(),
                               H5P_DEFAULT) < 0)
            r.fail_hdf5(path);
        name.resize(static_cast<std::size_t>(length));
        names.push_back(std::move(name));
    }
    return names;
}

std::vector<TextList> read_text(const Reader& r, hid_t root) {
    std::vector<TextList> lists;
    if (!r.has_link(root, "text", "/text")) return lists;
    const Handle group = r.group(root, "text", "/text");
    for (std::string& name : link_names(r, group.get(), "/text")) {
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
    const Handle h5 = open_file(r, file);
    const Handle root = r.make(H5Gopen2(h5.get(), "/", H5P_DEFAULT), H5Gclose, "/");
    State state;
    state.header = read_header(r, root.get());
    state.cloud = read_particles(r, root.get(), state.header.material_names.size());
    state.solver = read_solver(r, root.get());
    state.text = read_text(r, root.get());
    const htri_t has_hash = H5Aexists(root.get(), "content_hash");
    if (has_hash < 0) r.fail_hdf5("/");
    if (has_hash > 0) {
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
