// write_state: the state file's writer (layout in io/state_h5.hpp).
#include "io/state_h5.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstddef>
#include <cstring>
#include <set>
#include <stdexcept>
#include <utility>
#include <vector>

#include <fcntl.h>
#include <fmt/format.h>
#include <hdf5.h>
#include <unistd.h>

#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/hdf5_support.hpp"
#include "io/hdf5_writer.hpp"
#include "io/state_h5_detail.hpp"

namespace frana::io {

namespace fs = std::filesystem;

namespace {

using h5::coefficients;
using h5::file_access;
using h5::H5Type;
using h5::Handle;
using h5::QuietErrors;
using h5::skip_hdf5_exit_cleanup;
using state_h5::bad_link_name;
using state_h5::bad_material;
using state_h5::bad_solver_array;
using state_h5::content_hash;
using state_h5::format_name;

/// Rows per chunk: 768 KiB for an n x 3 double array, within HDF5's default 1 MiB chunk cache.
constexpr hsize_t chunk_rows = 32768;
/// Fastest deflate level: after the shuffle filter, the gain of higher levels is small on
/// particle data (random-looking mantissas) and costs write time at every checkpoint.
constexpr unsigned deflate_level = 1;

/// Flushes `file` to the storage device: the rename that follows then publishes data that a
/// crash of the machine cannot take back.
void sync_to_disk(const fs::path& file, const std::string& target) {
    const int fd = ::open(file.c_str(), O_RDONLY);
    if (fd < 0 || ::fsync(fd) != 0) {
        const std::string reason = std::strerror(errno);
        if (fd >= 0) ::close(fd);
        throw InputError(fmt::format("{}: cannot write ({})", target, reason));
    }
    ::close(fd);
}

/// The shared writer, and the arrays of a state: chunked and compressed above chunk_rows rows.
class Writer : public h5::Writer<InputError> {
public:
    using h5::Writer<InputError>::Writer;

    /// Dataset `name` in `group` of rows x columns values (1-D if columns == 0).
    template <typename T>
    void array(hid_t group, const std::string& path, const char* name, std::span<const T> values,
               hsize_t columns) const {
        const int rank = columns == 0 ? 1 : 2;
        const hsize_t rows = columns == 0 ? values.size() : values.size() / columns;
        const std::array<hsize_t, 2> dims{rows, columns};
        Handle space = make(H5Screate_simple(rank, dims.data(), nullptr), H5Sclose, path);
        Handle dcpl = make(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, path);
        if (rows > chunk_rows) {
            const std::array<hsize_t, 2> chunk{chunk_rows, columns};
            check(H5Pset_chunk(dcpl.get(), rank, chunk.data()), path);
            if (H5Zfilter_avail(H5Z_FILTER_DEFLATE) > 0) {
                check(H5Pset_shuffle(dcpl.get()), path);
                check(H5Pset_deflate(dcpl.get(), deflate_level), path);
            }
        }
        Handle dataset = make(H5Dcreate2(group, name, H5Type<T>::file(), space.get(), H5P_DEFAULT,
                                         dcpl.get(), H5P_DEFAULT),
                              H5Dclose, path);
        if (!values.empty())
            check(H5Dwrite(dataset.get(), H5Type<T>::memory(), H5S_ALL, H5S_ALL, H5P_DEFAULT,
                           values.data()),
                  path);
        check(dataset.close(), path);
    }
};

void write_header(const Writer& w, hid_t root, const StateHeader& h) {
    w.attribute(root, "/", "format", std::string(format_name));
    w.attribute(root, "/", "format_version", state_format_version);
    w.attribute(root, "/", "case_name", h.case_name);
    w.attribute(root, "/", "frana_version", h.frana_version);
    w.attribute(root, "/", "case_hash", h.case_hash);
    w.attribute(root, "/", "crs_wkt", h.crs_wkt);
    w.attribute(root, "/", "origin", H5Type<double>::file(), H5Type<double>::memory(),
                h.origin.data(), 3);
    w.attribute(root, "/", "time", h.time);
    w.attribute(root, "/", "step", h.step);
    w.attribute(root, "/", "dt", h.dt);
    w.strings(root, "/materials", "materials", h.material_names);
}

/// Group creation properties that keep up to 64 links in the group's own object header, whose
/// checksum turns a damaged byte there into a read error. With the default (dense storage past
/// 8 links) the links go to a fractal heap, and HDF5's reader can free a wild pointer while it
/// lists a damaged one (CheckpointTest.CorruptedBytesAreCaughtOrHarmless under ASan).
Handle compact_links(const Writer& w, const std::string& path) {
    Handle gcpl = w.make(H5Pcreate(H5P_GROUP_CREATE), H5Pclose, path);
    w.check(H5Pset_link_phase_change(gcpl.get(), 64, 48), path);
    return gcpl;
}

void write_particles(const Writer& w, hid_t root, const model::ParticleCloud& cloud) {
    Handle group = w.group(root, "particles", "/particles", compact_links(w, "/particles").get());
    const hid_t g = group.get();
    w.attribute(g, "/particles", "count", static_cast<std::int64_t>(cloud.size()));
    w.array(g, "/particles/position", "position", coefficients(cloud.position()), 3);
    w.array(g, "/particles/velocity", "velocity", coefficients(cloud.velocity()), 3);
    w.array(g, "/particles/pressure", "pressure", cloud.pressure(), 0);
    w.array(g, "/particles/material", "material", cloud.material(), 0);
    w.array(g, "/particles/flags", "flags", cloud.flags(), 0);
    w.array(g, "/particles/volume", "volume", cloud.volume(), 0);
    w.array(g, "/particles/normal", "normal", coefficients(cloud.normal()), 3);
    w.array(g, "/particles/boundary", "boundary", cloud.boundary(), 0);
    w.array(g, "/particles/area", "area", cloud.area(), 0);
    w.array(g, "/particles/acceleration", "acceleration", coefficients(cloud.acceleration()), 3);
    w.array(g, "/particles/pressure_rate", "pressure_rate", cloud.pressure_rate(), 0);
    w.check(group.close(), "/particles");
}

void write_solver(const Writer& w, hid_t root, std::span<const SolverArray> solver) {
    if (solver.empty()) return;
    Handle group = w.group(root, "solver", "/solver", compact_links(w, "/solver").get());
    for (const SolverArray& a : solver) {
        const auto columns = static_cast<hsize_t>(a.columns == 1 ? 0 : a.columns);
        w.array(group.get(), "/solver/" + a.name, a.name.c_str(), std::span<const real>(a.values),
                columns);
    }
    w.check(group.close(), "/solver");
}

void write_text(const Writer& w, hid_t root, std::span<const TextList> text) {
    if (text.empty()) return;
    Handle group = w.group(root, "text", "/text", compact_links(w, "/text").get());
    for (const TextList& t : text)
        w.strings(group.get(), "/text/" + t.name, t.name.c_str(), t.values);
    w.check(group.close(), "/text");
}

void check_writable(const fs::path& file, const StateHeader& header,
                    const model::ParticleCloud& cloud, std::span<const SolverArray> solver,
                    std::span<const TextList> text) {
    std::string problem = bad_material(cloud.material(), header.material_names.size());
    std::set<std::string> names;
    for (const SolverArray& a : solver) {
        if (problem.empty()) problem = bad_solver_array(a);
        if (problem.empty() && !names.insert(a.name).second)
            problem = fmt::format("solver array {} is given twice", a.name);
    }
    std::set<std::string> text_names;
    for (const TextList& t : text) {
        if (problem.empty()) problem = bad_link_name(t.name, "text list");
        if (problem.empty() && !text_names.insert(t.name).second)
            problem = fmt::format("text list {} is given twice", t.name);
    }
    if (!problem.empty())
        throw std::invalid_argument(
            fmt::format("{}: cannot write state: {}", file.string(), problem));
}

} // namespace

void write_state(const fs::path& file, const StateHeader& header, const model::ParticleCloud& cloud,
                 std::span<const SolverArray> solver) {
    write_state(file, header, cloud, solver, {});
}

void write_state(const fs::path& file, const StateHeader& header, const model::ParticleCloud& cloud,
                 std::span<const SolverArray> solver, std::span<const TextList> text) {
    skip_hdf5_exit_cleanup();
    check_writable(file, header, cloud, solver, text);
    const std::string hash = [&] {
        // The hash follows the order the reader returns: name order.
        std::vector<SolverArray> s(solver.begin(), solver.end());
        std::sort(s.begin(), s.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
        std::vector<TextList> t(text.begin(), text.end());
        std::sort(t.begin(), t.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
        return content_hash(header, cloud, s, t);
    }();
    write_atomically(file, [&](const fs::path& tmp) {
        const QuietErrors quiet;
        const Writer w(file.string());
        // The 1.8 format: readable by every HDF5 since 1.8, and it stores attributes larger
        // than 64 KiB (a long CRS WKT) that the default earliest format refuses.
        const Handle fapl = w.make(file_access(), H5Pclose, "the file");
        w.check(H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V18, H5F_LIBVER_V18), "the file");
        Handle h5 = w.make(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()), H5Fclose,
                           "the file");
        {
            const Handle root = w.make(H5Gopen2(h5.get(), "/", H5P_DEFAULT), H5Gclose, "/");
            write_header(w, root.get(), header);
            write_particles(w, root.get(), cloud);
            write_solver(w, root.get(), solver);
            write_text(w, root.get(), text);
            w.attribute(root.get(), "/", "content_hash", hash);
        }
        w.check(h5.close(), "the file"); // the final flush: a full disk may only show here
        sync_to_disk(tmp, file.string());
    });
}

} // namespace frana::io
