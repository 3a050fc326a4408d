#pragma once
// HDF5 plumbing shared by the io/ files that read and write HDF5 (state_h5, envelope_h5): the
// owner of an identifier, the quiet error stack, the error text, the element types, Vec3 arrays as
// doubles, the shape of an array and the file access properties. A private header of src/io:
// nothing outside it includes HDF5.
#include <cstdint>
#include <span>
#include <string>
#include <utility>

#include <hdf5.h>

#include "core/types.hpp"

namespace frana::io::h5 {

/// Owns one HDF5 identifier and closes it with the matching H5?close.
class Handle {
public:
    using Closer = herr_t (*)(hid_t);
    Handle(hid_t id, Closer closer) : id_(id), close_(closer) {}
    Handle(const Handle&) = delete;
    Handle& operator=(const Handle&) = delete;
    Handle(Handle&& other) noexcept
        : id_(std::exchange(other.id_, H5I_INVALID_HID)), close_(other.close_) {}
    Handle& operator=(Handle&&) = delete;
    ~Handle() { close(); }

    [[nodiscard]] hid_t get() const { return id_; }
    /// Closes now; returns HDF5's status (negative if closing failed, e.g. a failed flush).
    herr_t close() {
        const herr_t status = id_ >= 0 ? close_(id_) : 0;
        id_ = H5I_INVALID_HID;
        return status;
    }

private:
    hid_t id_;
    Closer close_;
};

/// Stops HDF5 from printing its error stack while alive (we report errors ourselves).
class QuietErrors {
public:
    QuietErrors() {
        H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
        H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    }
    QuietErrors(const QuietErrors&) = delete;
    QuietErrors& operator=(const QuietErrors&) = delete;
    ~QuietErrors() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }

private:
    H5E_auto2_t func_ = nullptr;
    void* data_ = nullptr;
};

/// The most specific message on HDF5's error stack (e.g. "truncated file: eof = ..."); clears it.
inline std::string hdf5_reason() {
    std::string reason;
    const auto innermost = [](unsigned n, const H5E_error2_t* error, void* out) -> herr_t {
        if (n == 0 && error->desc != nullptr) *static_cast<std::string*>(out) = error->desc;
        return 0;
    };
    H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, innermost, &reason);
    H5Eclear2(H5E_DEFAULT);
    // Error messages are one line: a failed write's message carries ctime()'s newline.
    for (char& c : reason)
        if (c == '\n' || c == '\r') c = ' ';
    return reason.empty() ? std::string("HDF5 error") : reason;
}

template <typename T>
struct H5Type;
template <>
struct H5Type<double> {
    static hid_t memory() { return H5T_NATIVE_DOUBLE; }
    static hid_t file() { return H5T_IEEE_F64LE; }
    static constexpr H5T_class_t type_class = H5T_FLOAT;
};
template <>
struct H5Type<std::int32_t> {
    static hid_t memory() { return H5T_NATIVE_INT32; }
    static hid_t file() { return H5T_STD_I32LE; }
    static constexpr H5T_class_t type_class = H5T_INTEGER;
};
template <>
struct H5Type<std::int64_t> {
    static hid_t memory() { return H5T_NATIVE_INT64; }
    static hid_t file() { return H5T_STD_I64LE; }
    static constexpr H5T_class_t type_class = H5T_INTEGER;
};
template <>
struct H5Type<std::uint8_t> {
    static hid_t memory() { return H5T_NATIVE_UINT8; }
    static hid_t file() { return H5T_STD_U8LE; }
    static constexpr H5T_class_t type_class = H5T_INTEGER;
};

static_assert(sizeof(Vec3) == 3 * sizeof(real), "Vec3 arrays are written as n x 3 doubles");

/// The coefficients of an array of Vec3, as the n x 3 doubles they are stored as.
inline std::span<const real> coefficients(std::span<const Vec3> v) {
    return v.empty() ? std::span<const real>{}
                     : std::span<const real>(v.front().data(), 3 * v.size());
}
inline std::span<real> coefficients(std::span<Vec3> v) {
    return v.empty() ? std::span<real>{} : std::span<real>(v.front().data(), 3 * v.size());
}

/// The shape of an array of `rows` rows: a list (1-D) or a table (2-D, rows x columns).
struct Shape {
    bool table = false;
    hsize_t columns = 1;
};
inline constexpr Shape list{false, 1};
constexpr Shape table(hsize_t columns) {
    return {true, columns};
}

/// File access properties: HDF5's advisory file lock where the file system supports it, and
/// no failure where it does not (some network file systems have no flock).
inline hid_t file_access() {
    const hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
#if H5_VERSION_GE(1, 10, 7) && !(H5_VERS_MAJOR == 1 && H5_VERS_MINOR == 12 && H5_VERS_RELEASE == 0)
    if (fapl >= 0 && H5Pset_file_locking(fapl, true, true) < 0) {
        H5Pclose(fapl);
        return H5I_INVALID_HID;
    }
#endif
    return fapl;
}

/// Asks HDF5 not to run its own clean-up at process exit. After a failed read of a file with
/// corrupt metadata, HDF5 1.10 cannot close some internal objects and prints a list of them to
/// stderr at exit, after our one-line error. Every file of ours is closed explicitly (Handle),
/// so there is nothing left for that clean-up to flush. Only effective before HDF5's first
/// call in the process; harmless (ignored) after it.
inline void skip_hdf5_exit_cleanup() {
    static const bool done = [] {
        H5dont_atexit();
        return true;
    }();
    static_cast<void>(done);
}

} // namespace frana::io::h5
