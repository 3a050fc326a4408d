#include "io/envelope_h5.hpp"

#include <cstddef>
#include <cstring>
#include <limits>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <hdf5.h>

#include "io/hdf5_reader.hpp"
#include "io/hdf5_support.hpp"
#include "io/hdf5_writer.hpp"

#include "core/error.hpp"
#include "core/exit_codes.hpp"

namespace frana::io {

namespace fs = std::filesystem;

namespace {

constexpr const char* format_name = "frana-envelope";
constexpr const char* expected_file = "an envelope file written by frana run (OUT/envelope.h5)";
/// Rows per chunk above which arrays are chunked and compressed (as io/state_h5 does).
constexpr hsize_t chunk_rows = 32768;

// --- HDF5 plumbing ------------------------------------------------------------------------------

using Id = h5::Handle;
using Quiet = h5::QuietErrors;
using h5::coefficients;
using h5::file_access;
using h5::H5Type;
using h5::list;
using h5::Shape;
using h5::skip_hdf5_exit_cleanup;
using h5::table;

/// Why the arrays of `d` do not fit together; empty if they do.
std::string inconsistency(const EnvelopeData& d) {
    const std::size_t n = d.position.size();
    const std::size_t k = d.materials.size();
    const auto check = [&](const char* name, std::size_t size, std::size_t expected,
                           const char* per) -> std::string {
        if (size == expected) return {};
        return fmt::format("{} has {} values for {} basal nodes and {} materials (expected {}, {})",
                           name, size, n, k, expected, per);
    };
    std::string p;
    const auto first = [&p](std::string s) {
        if (p.empty()) p = std::move(s);
    };
    first(check("water", d.water.size(), k, "one per material"));
    first(check("normal", d.normal.size(), n, "one per node"));
    first(check("area", d.area.size(), n, "one per node"));
    first(check("surface", d.surface.size(), n, "one per node"));
    first(check("initial_water_elevation", d.initial_water_elevation.size(), n, "one per node"));
    first(check("max_flow_height", d.max_flow_height.size(), n * k, "nodes x materials"));
    first(check("flow_height", d.flow_height.size(), n * k, "nodes x materials"));
    first(check("max_surface_elevation", d.max_surface_elevation.size(), n, "one per node"));
    first(check("max_speed", d.max_speed.size(), n, "one per node"));
    first(check("arrival_time", d.arrival_time.size(), n * k, "nodes x materials"));
    first(check("wetted", d.wetted.size(), n, "one per node"));
    if (d.grid) {
        const EnvelopeGrid& g = *d.grid;
        first(check("grid ij", g.ij.size(), n, "one per node"));
        if (p.empty() && (g.nx < 0 || g.ny < 0))
            p = fmt::format("grid is {} x {} nodes (expected non-negative sizes)", g.nx, g.ny);
        for (std::size_t b = 0; p.empty() && b < g.ij.size(); ++b)
            if (g.ij[b][0] < 0 || g.ij[b][0] >= g.nx || g.ij[b][1] < 0 || g.ij[b][1] >= g.ny)
                p = fmt::format("grid ij of basal node {} is ({}, {}), outside the {} x {} grid", b,
                                g.ij[b][0], g.ij[b][1], g.nx, g.ny);
    }
    return p;
}

// --- writing ------------------------------------------------------------------------------------

/// The shared writer, with outputs' failures and no object timestamps, and the per-node arrays
/// of an envelope.
class Writer : public h5::Writer<OutputFailure> {
public:
    using h5::Writer<OutputFailure>::Writer;

    /// A creation property list without object timestamps: the same envelope gives the same
    /// bytes (a resumed run and an unbroken one are compared file to file).
    [[nodiscard]] Id untimed(hid_t kind, const std::string& path) const {
        Id plist = make(H5Pcreate(kind), H5Pclose, path);
        check(H5Pset_obj_track_times(plist.get(), false), path);
        return plist;
    }

    /// Dataset `path` (named `name` in `group`) of rows x columns values (Shape::list: 1-D).
    template <typename T>
    void array(hid_t group, const std::string& path, const char* name, std::span<const T> values,
               Shape shape, hsize_t rows) const {
        const int rank = shape.table ? 2 : 1;
        const hsize_t columns = shape.columns;
        const std::array<hsize_t, 2> dims{rows, columns};
        const Id space = make(H5Screate_simple(rank, dims.data(), nullptr), H5Sclose, path);
        const Id dcpl = untimed(H5P_DATASET_CREATE, path);
        if (rows > chunk_rows && (!shape.table || columns > 0)) {
            const std::array<hsize_t, 2> chunk{chunk_rows, columns};
            check(H5Pset_chunk(dcpl.get(), rank, chunk.data()), path);
            if (H5Zfilter_avail(H5Z_FILTER_DEFLATE) > 0) {
                check(H5Pset_shuffle(dcpl.get()), path);
                check(H5Pset_deflate(dcpl.get(), 1), path);
            }
        }
        Id dataset = make(H5Dcreate2(group, name, H5Type<T>::file(), space.get(), H5P_DEFAULT,
                                     dcpl.get(), H5P_DEFAULT),
                          H5Dclose, path);
        if (!values.empty())
            check(H5Dwrite(dataset.get(), H5Type<T>::memory(), H5S_ALL, H5S_ALL, H5P_DEFAULT,
                           values.data()),
                  path);
        check(dataset.close(), path);
    }

    void strings(hid_t loc, const std::string& path, const char* name,
                 const std::vector<std::string>& values) const {
        const Id dcpl = untimed(H5P_DATASET_CREATE, path);
        h5::Writer<OutputFailure>::strings(loc, path, name, values, dcpl.get());
    }

    [[nodiscard]] Id group(hid_t loc, const char* name, const std::string& path) const {
        const Id gcpl = untimed(H5P_GROUP_CREATE, path);
        return h5::Writer<OutputFailure>::group(loc, name, path, gcpl.get());
    }
};

// --- reading ------------------------------------------------------------------------------------

/// The shared reader, and the per-node arrays of an envelope.
class Reader : public h5::Reader {
public:
    using h5::Reader::Reader;

    /// Reads dataset `path` (`name` in `group`), which must have `rows` rows of `shape`.
    template <typename T>
    std::vector<T> array(hid_t group, const std::string& path, const char* name, hsize_t rows,
                         Shape expected, const std::string& why) const {
        const Id d = dataset(group, name, path, rows, expected, why);
        return read<T>(d.get(), rows * expected.columns, path);
    }
};

} // namespace

void write_envelope(const fs::path& file, const EnvelopeData& data) {
    if (const std::string problem = inconsistency(data); !problem.empty())
        throw_input_error(file.string(), "envelope", problem);
    skip_hdf5_exit_cleanup();
    const Quiet quiet;
    const Writer w(file.string());
    // The 1.8 format: readable by every HDF5 since 1.8, and attributes larger than 64 KiB (a
    // long CRS WKT) are stored, which the earliest format refuses.
    const Id fapl = w.make(file_access(), H5Pclose, "the file");
    w.check(H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V18, H5F_LIBVER_V18), "the file");
    const Id fcpl = w.untimed(H5P_FILE_CREATE, "the file"); // the root group's timestamps
    Id h5 = w.make(H5Fcreate(file.c_str(), H5F_ACC_TRUNC, fcpl.get(), fapl.get()), H5Fclose,
                   "the file");
    const auto n = static_cast<hsize_t>(data.position.size());
    const auto k = static_cast<hsize_t>(data.materials.size());
    {
        const Id root = w.make(H5Gopen2(h5.get(), "/", H5P_DEFAULT), H5Gclose, "/");
        const hid_t r = root.get();
        w.attribute(r, "/", "format", std::string(format_name));
        w.attribute(r, "/", "format_version", envelope_format_version);
        w.attribute(r, "/", "case_name", data.case_name);
        w.attribute(r, "/", "frana_version", data.frana_version);
        w.attribute(r, "/", "crs_wkt", data.crs_wkt);
        w.attribute(r, "/", "origin", H5Type<double>::file(), H5Type<double>::memory(),
                    data.origin.data(), 3);
        w.attribute(r, "/", "time", data.time);
        w.attribute(r, "/", "spacing", data.spacing);
        w.attribute(r, "/", "still_water_level", data.still_water_level);
        w.attribute(r, "/", "arrival_threshold", data.arrival_threshold);
        w.strings(r, "/materials", "materials", data.materials);
        w.array(r, "/water", "water", std::span<const std::uint8_t>(data.water), list, k);

        if (data.grid) {
            const EnvelopeGrid& g = *data.grid;
            Id group = w.group(r, "grid", "/grid");
            w.attribute(group.get(), "/grid", "nx", g.nx);
            w.attribute(group.get(), "/grid", "ny", g.ny);
            w.attribute(group.get(), "/grid", "x0", g.x0);
            w.attribute(group.get(), "/grid", "y0", g.y0);
            w.attribute(group.get(), "/grid", "spacing", g.spacing);
            std::vector<std::int64_t> ij;
            ij.reserve(2 * g.ij.size());
            for (const auto& p : g.ij) ij.insert(ij.end(), {p[0], p[1]});
            w.array(group.get(), "/grid/ij", "ij", std::span<const std::int64_t>(ij), table(2), n);
            w.check(group.close(), "/grid");
        }

        Id basal = w.group(r, "basal", "/basal");
        const hid_t b = basal.get();
        const auto doubles = [&](const char* name, const std::vector<real>& v, Shape shape) {
            w.array(b, std::string("/basal/") + name, name, std::span<const real>(v), shape, n);
        };
        w.array(b, "/basal/position", "position", coefficients(data.position), table(3), n);
        w.array(b, "/basal/normal", "normal", coefficients(data.normal), table(3), n);
        doubles("area", data.area, list);
        w.array(b, "/basal/surface", "surface", std::span<const std::int32_t>(data.surface), list,
                n);
        doubles("initial_water_elevation", data.initial_water_elevation, list);
        doubles("max_flow_height", data.max_flow_height, table(k));
        doubles("flow_height", data.flow_height, table(k));
        doubles("max_surface_elevation", data.max_surface_elevation, list);
        doubles("max_speed", data.max_speed, list);
        doubles("arrival_time", data.arrival_time, table(k));
        w.array(b, "/basal/wetted", "wetted", std::span<const std::uint8_t>(data.wetted), list, n);
        w.check(basal.close(), "/basal");
    }
    w.check(h5.close(), "the file"); // the final flush: a full disk may only show here
}

EnvelopeData read_envelope(const fs::path& file) {
    skip_hdf5_exit_cleanup();
    const Quiet quiet;
    const Reader r(file.string());
    const Id h5 = r.open_file(file, expected_file);
    const Id root = r.make(H5Gopen2(h5.get(), "/", H5P_DEFAULT), H5Gclose, "/");
    const hid_t g = root.get();

    if (!r.has_attribute(g, "format", "/") || r.string(g, "/", "format") != format_name)
        r.fail({}, "not a frana envelope file (no attribute format = \"frana-envelope\" on /)",
               expected_file);
    const auto version = r.scalar<std::int32_t>(g, "/", "format_version");
    if (version != envelope_format_version)
        r.fail("format_version", fmt::format("{} is not supported", version),
               std::to_string(envelope_format_version));

    EnvelopeData d;
    d.case_name = r.string(g, "/", "case_name");
    d.frana_version = r.string(g, "/", "frana_version");
    d.crs_wkt = r.string(g, "/", "crs_wkt");
    r.attribute(g, "/", "origin", std::span<double>(d.origin));
    d.time = r.scalar<double>(g, "/", "time");
    d.spacing = r.scalar<double>(g, "/", "spacing");
    d.still_water_level = r.scalar<double>(g, "/", "still_water_level");
    d.arrival_threshold = r.scalar<double>(g, "/", "arrival_threshold");
    {
        const Id materials = r.dataset(g, "materials", "/materials");
        d.materials = r.strings(materials.get(), "/materials");
    }
    const auto k = static_cast<hsize_t>(d.materials.size());
    const std::string per_material = fmt::format("{} materials in /materials", k);
    d.water = r.array<std::uint8_t>(g, "/water", "water", k, list, per_material);

    const Id basal = r.group(g, "basal", "/basal");
    const hid_t b = basal.get();
    hsize_t n = 0;
    {
        const Id position = r.dataset(b, "position", "/basal/position");
        const std::vector<hsize_t> dims = r.shape(H5Dget_space(position.get()), "/basal/position");
        if (dims.size() != 2 || dims[1] != 3)
            r.fail("/basal/position", "has the wrong shape", "n x 3");
        n = dims[0];
        if (n > static_cast<hsize_t>(std::numeric_limits<index_t>::max()))
            r.fail("/basal/position", fmt::format("has {} rows", n),
                   fmt::format("at most {}", std::numeric_limits<index_t>::max()));
    }
    const std::string per_node = fmt::format("{} basal nodes in /basal/position", n);
    const std::string per_both = per_node + " and " + per_material;
    const auto vectors = [&](const char* name, std::vector<Vec3>& out) {
        const std::vector<real> v =
            r.array<real>(b, std::string("/basal/") + name, name, n, table(3), per_node);
        out.resize(n);
        if (n > 0)
            std::memcpy(coefficients(std::span<Vec3>(out)).data(), v.data(),
                        v.size() * sizeof(real));
    };
    const auto doubles = [&](const char* name, Shape shape) {
        return r.array<real>(b, std::string("/basal/") + name, name, n, shape,
                             shape.table ? per_both : per_node);
    };
    vectors("position", d.position);
    vectors("normal", d.normal);
    d.area = doubles("area", list);
    d.surface = r.array<std::int32_t>(b, "/basal/surface", "surface", n, list, per_node);
    d.initial_water_elevation = doubles("initial_water_elevation", list);
    d.max_flow_height = doubles("max_flow_height", table(k));
    d.flow_height = doubles("flow_height", table(k));
    d.max_surface_elevation = doubles("max_surface_elevation", list);
    d.max_speed = doubles("max_speed", list);
    d.arrival_time = doubles("arrival_time", table(k));
    d.wetted = r.array<std::uint8_t>(b, "/basal/wetted", "wetted", n, list, per_node);

    if (r.has_link(g, "grid", "/grid")) {
        const Id grid = r.group(g, "grid", "/grid");
        EnvelopeGrid eg;
        eg.nx = r.scalar<std::int64_t>(grid.get(), "/grid", "nx");
        eg.ny = r.scalar<std::int64_t>(grid.get(), "/grid", "ny");
        eg.x0 = r.scalar<double>(grid.get(), "/grid", "x0");
        eg.y0 = r.scalar<double>(grid.get(), "/grid", "y0");
        eg.spacing = r.scalar<double>(grid.get(), "/grid", "spacing");
        const std::vector<std::int64_t> ij =
            r.array<std::int64_t>(grid.get(), "/grid/ij", "ij", n, table(2), per_node);
        eg.ij.resize(n);
        for (std::size_t i = 0; i < n; ++i) eg.ij[i] = {ij[2 * i], ij[2 * i + 1]};
        d.grid = std::move(eg);
    }
    if (const std::string problem = inconsistency(d); !problem.empty()) r.fail({}, problem);
    return d;
}

} // namespace frana::io
