#include "io/gis_h5.hpp"

#include <cmath>
#include <cstdint>
#include <memory>
#include <string>

#include <fmt/format.h>
#include <hdf5.h>

#include "core/error.hpp"

namespace frana::io {

namespace {

/// An HDF5 identifier closed by its H5?close when it goes out of scope.
struct Id {
    hid_t id = H5I_INVALID_HID;
    herr_t (*closer)(hid_t) = nullptr;
    Id(hid_t i, herr_t (*c)(hid_t)) : id(i), closer(c) {}
    Id(const Id&) = delete;
    Id& operator=(const Id&) = delete;
    ~Id() {
        if (id >= 0) closer(id);
    }
    operator hid_t() const { return id; } // NOLINT(google-explicit-constructor)
};

/// Turns HDF5's error printing off while alive.
struct Quiet {
    H5E_auto2_t func = nullptr;
    void* data = nullptr;
    Quiet() {
        H5Eget_auto2(H5E_DEFAULT, &func, &data);
        H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    }
    Quiet(const Quiet&) = delete;
    Quiet& operator=(const Quiet&) = delete;
    ~Quiet() { H5Eset_auto2(H5E_DEFAULT, func, data); }
};

class Writer {
public:
    explicit Writer(std::string file) : file_(std::move(file)) {}
    void check(herr_t status, const std::string& what) const {
        if (status < 0) throw_input_error(file_, "", fmt::format("cannot write {}", what));
    }
    hid_t check_id(hid_t id, const std::string& what) const {
        if (id < 0) throw_input_error(file_, "", fmt::format("cannot write {}", what));
        return id;
    }
    void attribute(hid_t at, const char* name, double v) const {
        const Id space(H5Screate(H5S_SCALAR), H5Sclose);
        const Id a(
            check_id(H5Acreate2(at, name, H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT), name),
            H5Aclose);
        check(H5Awrite(a, H5T_NATIVE_DOUBLE, &v), name);
    }
    void attribute(hid_t at, const char* name, std::int64_t v) const {
        const Id space(H5Screate(H5S_SCALAR), H5Sclose);
        const Id a(
            check_id(H5Acreate2(at, name, H5T_STD_I64LE, space, H5P_DEFAULT, H5P_DEFAULT), name),
            H5Aclose);
        check(H5Awrite(a, H5T_NATIVE_INT64, &v), name);
    }
    void attribute(hid_t at, const char* name, const std::string& v) const {
        const Id type(H5Tcopy(H5T_C_S1), H5Tclose);
        H5Tset_size(type, std::max<std::size_t>(1, v.size()));
        H5Tset_cset(type, H5T_CSET_UTF8);
        const Id space(H5Screate(H5S_SCALAR), H5Sclose);
        const Id a(check_id(H5Acreate2(at, name, type, space, H5P_DEFAULT, H5P_DEFAULT), name),
                   H5Aclose);
        const std::string padded = v.empty() ? std::string(1, '\0') : v;
        check(H5Awrite(a, type, padded.data()), name);
    }
    void doubles(hid_t at, const char* name, const real* v, hsize_t rows, hsize_t cols) const {
        const hsize_t dims[2] = {rows, cols};
        const Id space(H5Screate_simple(cols == 1 ? 1 : 2, dims, nullptr), H5Sclose);
        const Id d(check_id(H5Dcreate2(at, name, H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT,
                                       H5P_DEFAULT),
                            name),
                   H5Dclose);
        if (rows * cols > 0)
            check(H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v), name);
    }
    void int64s(hid_t at, const char* name, const std::vector<std::int64_t>& v) const {
        const hsize_t dims[1] = {v.size()};
        const Id space(H5Screate_simple(1, dims, nullptr), H5Sclose);
        const Id d(check_id(H5Dcreate2(at, name, H5T_STD_I64LE, space, H5P_DEFAULT, H5P_DEFAULT,
                                       H5P_DEFAULT),
                            name),
                   H5Dclose);
        if (!v.empty())
            check(H5Dwrite(d, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), name);
    }
    [[nodiscard]] hid_t group(hid_t at, const std::string& name) const {
        return check_id(H5Gcreate2(at, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), name);
    }
    void paths(hid_t at, const char* name, const LocalPaths& paths) const {
        const Id g(group(at, name), H5Gclose);
        std::vector<real> points;
        std::vector<std::int64_t> parts;
        for (const auto& path : paths) {
            parts.push_back(static_cast<std::int64_t>(points.size() / 2));
            for (const auto& p : path) points.insert(points.end(), {p[0], p[1]});
        }
        parts.push_back(static_cast<std::int64_t>(points.size() / 2));
        doubles(g, "points", points.data(), points.size() / 2, 2);
        int64s(g, "parts", parts);
    }

private:
    std::string file_;
};

class Reader {
public:
    explicit Reader(std::string file) : file_(std::move(file)) {}
    [[noreturn]] void fail(const std::string& what) const {
        throw_input_error(file_, "", fmt::format("cannot read {}", what));
    }
    hid_t check_id(hid_t id, const std::string& what) const {
        if (id < 0) fail(what);
        return id;
    }
    template <typename T>
    T attribute(hid_t at, const char* name, hid_t type) const {
        const Id a(check_id(H5Aopen(at, name, H5P_DEFAULT), name), H5Aclose);
        T v{};
        if (H5Aread(a, type, &v) < 0) fail(name);
        return v;
    }
    std::string text(hid_t at, const char* name) const {
        const Id a(check_id(H5Aopen(at, name, H5P_DEFAULT), name), H5Aclose);
        const Id type(H5Aget_type(a), H5Tclose);
        if (H5Tget_class(type) != H5T_STRING || H5Tis_variable_str(type) > 0) fail(name);
        std::string v(H5Tget_size(type), '\0');
        if (H5Aread(a, type, v.data()) < 0) fail(name);
        v.resize(v.find('\0') == std::string::npos ? v.size() : v.find('\0'));
        return v;
    }
    std::vector<real> doubles(hid_t at, const char* name, hsize_t expected = 0) const {
        const Id d(check_id(H5Dopen2(at, name, H5P_DEFAULT), name), H5Dclose);
        const Id space(H5Dget_space(d), H5Sclose);
        const hssize_t n = H5Sget_simple_extent_npoints(space);
        if (n < 0 || (expected > 0 && static_cast<hsize_t>(n) != expected)) fail(name);
        std::vector<real> v(static_cast<std::size_t>(n));
        if (n > 0 && H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
            fail(name);
        return v;
    }
    std::vector<std::int64_t> int64s(hid_t at, const char* name) const {
        const Id d(check_id(H5Dopen2(at, name, H5P_DEFAULT), name), H5Dclose);
        const Id space(H5Dget_space(d), H5Sclose);
        const hssize_t n = H5Sget_simple_extent_npoints(space);
        if (n < 0) fail(name);
        std::vector<std::int64_t> v(static_cast<std::size_t>(n));
        if (n > 0 && H5Dread(d, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
            fail(name);
        return v;
    }
    LocalPaths paths(hid_t at, const char* name) const {
        const Id g(check_id(H5Gopen2(at, name, H5P_DEFAULT), name), H5Gclose);
        const std::vector<real> points = doubles(g, "points");
        const std::vector<std::int64_t> parts = int64s(g, "parts");
        LocalPaths out;
        for (std::size_t k = 0; k + 1 < parts.size(); ++k) {
            if (parts[k] < 0 || parts[k + 1] < parts[k] ||
                static_cast<std::size_t>(2 * parts[k + 1]) > points.size())
                fail(fmt::format("{}/parts", name));
            auto& path = out.emplace_back();
            for (auto p = parts[k]; p < parts[k + 1]; ++p)
                path.push_back({points[static_cast<std::size_t>(2 * p)],
                                points[static_cast<std::size_t>(2 * p + 1)]});
        }
        return out;
    }

private:
    std::string file_;
};

constexpr const char* figure_names[] = {"runout_length", "max_runup_elevation", "deposit_area",
                                        "duration"};

} // namespace

void append_gis_data(const std::filesystem::path& file, const GisData& data) {
    const Quiet quiet;
    const Writer w(file.string());
    const model::HeightField& t = data.terrain;
    const Id f(w.check_id(H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), "(open)"), H5Fclose);
    const Id g(w.group(f, "gis"), H5Gclose);
    w.attribute(g, "nx", static_cast<std::int64_t>(t.nx()));
    w.attribute(g, "ny", static_cast<std::int64_t>(t.ny()));
    w.attribute(g, "spacing", t.spacing());
    w.attribute(g, "x0", t.x0());
    w.attribute(g, "y0", t.y0());
    w.doubles(g, "terrain", t.values().data(), static_cast<hsize_t>(t.ny()),
              static_cast<hsize_t>(t.nx()));
    w.doubles(g, "sliding_surface", data.sliding_surface.values().data(),
              static_cast<hsize_t>(t.ny()), static_cast<hsize_t>(t.nx()));
    const Id bodies(w.group(g, "bodies"), H5Gclose);
    for (std::size_t k = 0; k < data.bodies.size(); ++k) {
        const GisBody& b = data.bodies[k];
        const Id bg(w.group(bodies, std::to_string(k)), H5Gclose);
        w.attribute(bg, "name", b.name);
        w.attribute(bg, "material", b.material);
        w.attribute(bg, "kind", b.kind);
        w.attribute(bg, "volume_raster", b.volume_raster);
        w.attribute(bg, "volume_particles", b.volume_particles);
    }
    const Id obs(w.group(g, "observations"), H5Gclose);
    w.attribute(obs, "source", data.observations.source);
    for (const auto& [name, value] : data.observations.figures)
        w.attribute(obs, name.c_str(), value);
    w.paths(obs, "trimline", data.observations.trimline);
    w.paths(obs, "deposit", data.observations.deposit);
}

GisData read_gis_data(const std::filesystem::path& file) {
    const Quiet quiet;
    const Reader r(file.string());
    const Id f(r.check_id(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), "the file"),
               H5Fclose);
    const Id g(r.check_id(H5Gopen2(f, "gis", H5P_DEFAULT), "/gis"), H5Gclose);
    const auto nx = r.attribute<std::int64_t>(g, "nx", H5T_NATIVE_INT64);
    const auto ny = r.attribute<std::int64_t>(g, "ny", H5T_NATIVE_INT64);
    const auto h = r.attribute<double>(g, "spacing", H5T_NATIVE_DOUBLE);
    const auto x0 = r.attribute<double>(g, "x0", H5T_NATIVE_DOUBLE);
    const auto y0 = r.attribute<double>(g, "y0", H5T_NATIVE_DOUBLE);
    if (nx < 2 || ny < 2 || !(h > 0)) r.fail("/gis (grid attributes)");
    const auto n = static_cast<hsize_t>(nx * ny);
    GisData data;
    data.terrain = model::HeightField(x0, y0, h, static_cast<index_t>(nx), static_cast<index_t>(ny),
                                      r.doubles(g, "terrain", n));
    data.sliding_surface =
        model::HeightField(x0, y0, h, static_cast<index_t>(nx), static_cast<index_t>(ny),
                           r.doubles(g, "sliding_surface", n));
    const Id bodies(r.check_id(H5Gopen2(g, "bodies", H5P_DEFAULT), "/gis/bodies"), H5Gclose);
    for (int k = 0;; ++k) {
        const std::string name = std::to_string(k);
        if (H5Lexists(bodies, name.c_str(), H5P_DEFAULT) <= 0) break;
        const Id bg(r.check_id(H5Gopen2(bodies, name.c_str(), H5P_DEFAULT), name), H5Gclose);
        data.bodies.push_back({r.text(bg, "name"), r.text(bg, "material"), r.text(bg, "kind"),
                               r.attribute<double>(bg, "volume_raster", H5T_NATIVE_DOUBLE),
                               r.attribute<double>(bg, "volume_particles", H5T_NATIVE_DOUBLE)});
    }
    const Id obs(r.check_id(H5Gopen2(g, "observations", H5P_DEFAULT), "/gis/observations"),
                 H5Gclose);
    data.observations.source = r.text(obs, "source");
    for (const char* name : figure_names)
        if (H5Aexists(obs, name) > 0)
            data.observations.figures.emplace_back(
                name, r.attribute<double>(obs, name, H5T_NATIVE_DOUBLE));
    data.observations.trimline = r.paths(obs, "trimline");
    data.observations.deposit = r.paths(obs, "deposit");
    return data;
}

} // namespace frana::io
