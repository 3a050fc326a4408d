#pragma once
// Reading HDF5 files of ours (state_h5, envelope_h5) with every failure or surprise turned into
// one InputError line "FILE: OBJECT: PROBLEM": a missing or mistyped object, a wrong shape, an
// integer that does not fit, a truncated or corrupt file. A private header of src/io: nothing
// outside it includes HDF5.
#include <algorithm>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <hdf5.h>

#include "core/error.hpp"
#include "io/hdf5_support.hpp"

namespace frana::io::h5 {

/// Aborts a read instead of clamping when a stored integer does not fit the memory type.
inline H5T_conv_ret_t refuse_out_of_range(H5T_conv_except_t, hid_t, hid_t, void*, void*, void*) {
    return H5T_CONV_ABORT;
}

/// Opens and reads HDF5 objects of one file, turning every failure or surprise into InputError
/// "FILE: OBJECT: PROBLEM". Make one inside QuietErrors: the error stack is ours to report.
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

    /// Opens `file` for reading; `expected` says what it should be, for the messages of a file
    /// that is missing or not HDF5.
    [[nodiscard]] Handle open_file(const std::filesystem::path& file,
                                   const std::string& expected) const {
        std::error_code ec;
        if (!std::filesystem::is_regular_file(file, ec))
            fail({}, std::filesystem::exists(file, ec) ? "not a regular file" : "no such file",
                 expected);
        const htri_t is_hdf5 = H5Fis_hdf5(file.c_str());
        if (is_hdf5 < 0) fail_hdf5({});
        if (is_hdf5 == 0) fail({}, "not an HDF5 file", expected);
        const Handle fapl = make(file_access(), H5Pclose, {});
        return make(H5Fopen(file.c_str(), H5F_ACC_RDONLY, fapl.get()), H5Fclose, {});
    }

    [[nodiscard]] bool has_link(hid_t loc, const char* name, const std::string& object) const {
        const htri_t exists = H5Lexists(loc, name, H5P_DEFAULT);
        if (exists < 0) fail_hdf5(object);
        return exists > 0;
    }
    [[nodiscard]] bool has_attribute(hid_t loc, const char* name, const std::string& obj) const {
        const htri_t exists = H5Aexists(loc, name);
        if (exists < 0) fail_hdf5(obj);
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
    /// Opens dataset `path` (`name` in `loc`), which must have `rows` rows of `expected`; `why`
    /// says where that number of rows comes from, for the message.
    [[nodiscard]] Handle dataset(hid_t loc, const char* name, const std::string& path, hsize_t rows,
                                 Shape expected, const std::string& why) const {
        Handle d = dataset(loc, name, path);
        const std::vector<hsize_t> dims = shape(H5Dget_space(d.get()), path);
        const bool ok = expected.table
                            ? dims.size() == 2 && dims[0] == rows && dims[1] == expected.columns
                            : dims.size() == 1 && dims[0] == rows;
        if (!ok) {
            std::string actual = dims.empty() ? "a scalar" : std::to_string(dims[0]);
            if (dims.size() == 2) actual += fmt::format(" x {}", dims[1]);
            fail(path, fmt::format("has shape {}, inconsistent with {}", actual, why),
                 expected.table ? fmt::format("{} x {}", rows, expected.columns)
                                : std::to_string(rows));
        }
        return d;
    }
    [[nodiscard]] Handle attribute(hid_t loc, const std::string& object, const char* name) const {
        const std::string what = object + " attribute " + name;
        if (!has_attribute(loc, name, what))
            fail(object, fmt::format("missing attribute {}", name));
        return make(H5Aopen(loc, name, H5P_DEFAULT), H5Aclose, what);
    }

    /// The names of the links in `group` in name order.
    [[nodiscard]] std::vector<std::string> link_names(hid_t group, const std::string& path) const {
        H5G_info_t info;
        check(H5Gget_info(group, &info), path);
        std::vector<std::string> names;
        for (hsize_t i = 0; i < info.nlinks; ++i) {
            const ssize_t length = H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, i,
                                                      nullptr, 0, H5P_DEFAULT);
            if (length < 0) fail_hdf5(path);
            std::string name(static_cast<std::size_t>(length) + 1, '\0');
            if (H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(),
                                   name.size(), H5P_DEFAULT) < 0)
                fail_hdf5(path);
            name.resize(static_cast<std::size_t>(length));
            names.push_back(std::move(name));
        }
        return names;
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
    /// The `count` values of a dataset of T.
    template <typename T>
    [[nodiscard]] std::vector<T> read(hid_t dataset, hsize_t count, const std::string& path) const {
        std::vector<T> out(count);
        read(dataset, std::span<T>(out), path);
        return out;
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

} // namespace frana::io::h5
