#pragma once
// Writing HDF5 files of ours (state_h5, envelope_h5): the objects both create, with every
// failure turned into one line naming the file and the object. A private header of src/io:
// nothing outside it includes HDF5.
#include <algorithm>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <hdf5.h>

#include "io/hdf5_support.hpp"

namespace frana::io::h5 {

/// Creates HDF5 objects in one file, turning every failure into an `Error` (InputError,
/// OutputFailure) "FILE: cannot write OBJECT (REASON)". Make one inside QuietErrors: the error
/// stack is ours to report.
template <typename Error>
class Writer {
public:
    explicit Writer(std::string file) : file_(std::move(file)) {}

    [[noreturn]] void fail(const std::string& object) const {
        throw Error(fmt::format("{}: cannot write {} ({})", file_, object, hdf5_reason()));
    }
    void check(herr_t status, const std::string& object) const {
        if (status < 0) fail(object);
    }
    [[nodiscard]] Handle make(hid_t id, Handle::Closer close, const std::string& object) const {
        if (id < 0) fail(object);
        return {id, close};
    }

    /// A fixed-length UTF-8 string type of `size` bytes (at least 1), NUL-padded.
    [[nodiscard]] Handle string_type(std::size_t size, const std::string& object) const {
        Handle type = make(H5Tcopy(H5T_C_S1), H5Tclose, object);
        check(H5Tset_size(type.get(), std::max<std::size_t>(size, 1)), object);
        check(H5Tset_strpad(type.get(), H5T_STR_NULLPAD), object);
        check(H5Tset_cset(type.get(), H5T_CSET_UTF8), object);
        return type;
    }

    void attribute(hid_t loc, const std::string& object, const char* name, hid_t file_type,
                   hid_t memory_type, const void* value, hsize_t count = 1) const {
        const std::string what = object + " attribute " + name;
        Handle space =
            make(count == 1 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &count, nullptr),
                 H5Sclose, what);
        Handle attr = make(H5Acreate2(loc, name, file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT),
                           H5Aclose, what);
        check(H5Awrite(attr.get(), memory_type, value), what);
        check(attr.close(), what);
    }
    void attribute(hid_t loc, const std::string& object, const char* name,
                   const std::string& value) const {
        const Handle type = string_type(value.size(), object + " attribute " + name);
        std::string padded = value;
        padded.resize(std::max<std::size_t>(value.size(), 1), '\0');
        attribute(loc, object, name, type.get(), type.get(), padded.data());
    }
    template <typename T>
    void attribute(hid_t loc, const std::string& object, const char* name, const T& value) const {
        attribute(loc, object, name, H5Type<T>::file(), H5Type<T>::memory(), &value);
    }

    /// Dataset `name` in `loc` of fixed-length UTF-8 strings, created with `dcpl`.
    void strings(hid_t loc, const std::string& path, const char* name,
                 const std::vector<std::string>& values, hid_t dcpl = H5P_DEFAULT) const {
        std::size_t size = 1;
        for (const std::string& s : values) size = std::max(size, s.size());
        std::string packed(size * values.size(), '\0');
        for (std::size_t i = 0; i < values.size(); ++i)
            std::copy(values[i].begin(), values[i].end(),
                      packed.begin() + static_cast<std::ptrdiff_t>(i * size));
        const hsize_t count = values.size();
        const Handle type = string_type(size, path);
        Handle space = make(H5Screate_simple(1, &count, nullptr), H5Sclose, path);
        Handle dataset =
            make(H5Dcreate2(loc, name, type.get(), space.get(), H5P_DEFAULT, dcpl, H5P_DEFAULT),
                 H5Dclose, path);
        if (count > 0)
            check(H5Dwrite(dataset.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, packed.data()),
                  path);
        check(dataset.close(), path);
    }

    /// Group `name` in `loc`, created with `gcpl`.
    [[nodiscard]] Handle group(hid_t loc, const char* name, const std::string& path,
                               hid_t gcpl = H5P_DEFAULT) const {
        return make(H5Gcreate2(loc, name, H5P_DEFAULT, gcpl, H5P_DEFAULT), H5Gclose, path);
    }

private:
    std::string file_;
};

} // namespace frana::io::h5
