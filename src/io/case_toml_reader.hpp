#pragma once
// The case file reader's plumbing (io/case_toml): Reader turns TOML values into checked C++
// values, Table walks one table of the case with its key path, and a few value readers serve
// several sections. Every failure is one InputError line "FILE: KEY: problem (expected ...)".
// A private header of src/io: the sections are in io/case_toml_*.cpp.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "core/error.hpp"
#include "io/surface_mesh.hpp"
#include "model/CaseSpec.hpp"

namespace frana::io::case_toml {

using Keys = std::initializer_list<std::string_view>;
inline constexpr real inf = std::numeric_limits<real>::infinity();

/// An interval of valid values, for the check and for the message.
struct Range {
    real lo = -inf;
    real hi = inf;
    bool lo_open = false;
    bool hi_open = false;

    [[nodiscard]] bool contains(real x) const {
        return (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi);
    }
    [[nodiscard]] std::string describe() const {
        if (lo > -inf && hi < inf)
            return fmt::format("a number in {}{}, {}{}", lo_open ? '(' : '[', lo, hi,
                               hi_open ? ')' : ']');
        if (lo > -inf) return fmt::format("a number {} {}", lo_open ? ">" : ">=", lo);
        if (hi < inf) return fmt::format("a number {} {}", hi_open ? "<" : "<=", hi);
        return "a finite number";
    }
};

inline constexpr Range finite{};
inline constexpr Range positive{.lo = 0, .lo_open = true};
inline constexpr Range non_negative{.lo = 0};

inline std::string join(Keys keys) {
    std::string out;
    for (std::string_view k : keys) out += fmt::format("{}{}", out.empty() ? "" : ", ", k);
    return out;
}

inline std::string vec_text(const Vec3& v) {
    return fmt::format("[{:.6g}, {:.6g}, {:.6g}]", v.x(), v.y(), v.z());
}

inline std::string_view kind(const toml::node& n) {
    switch (n.type()) {
    case toml::node_type::string:
        return "a string";
    case toml::node_type::integer:
        return "an integer";
    case toml::node_type::floating_point:
        return "a float";
    case toml::node_type::boolean:
        return "a boolean";
    case toml::node_type::array:
        return "an array";
    case toml::node_type::table:
        return "a table";
    default:
        return "a date or time";
    }
}

/// Converts TOML values to checked C++ values; every failure names the file and the key path.
class Reader {
public:
    explicit Reader(std::string file) : file_(std::move(file)) {}

    [[noreturn]] void fail(const std::string& path, const std::string& problem,
                           const std::string& valid = {}) const {
        throw_input_error(file_, path, problem, valid);
    }
    [[noreturn]] void wrong_type(const toml::node& n, const std::string& path,
                                 const std::string& valid) const {
        fail(path, fmt::format("is {}", kind(n)), valid);
    }

    [[nodiscard]] real number(const toml::node& n, const std::string& path,
                              const Range& range) const {
        real x = 0;
        if (const auto* i = n.as_integer())
            x = static_cast<real>(i->get());
        else if (const auto* f = n.as_floating_point())
            x = f->get();
        else
            wrong_type(n, path, range.describe());
        if (!std::isfinite(x)) fail(path, fmt::format("{} is not finite", x), range.describe());
        if (!range.contains(x)) fail(path, fmt::format("{} is out of range", x), range.describe());
        return x;
    }

    /// An integer in [lo, hi]; a bound at the type's limit is left out of the message.
    [[nodiscard]] std::int64_t integer(const toml::node& n, const std::string& path,
                                       std::int64_t lo, std::int64_t hi) const {
        const std::string valid = hi >= std::numeric_limits<int>::max()
                                      ? fmt::format("an integer >= {}", lo)
                                      : fmt::format("an integer in [{}, {}]", lo, hi);
        const auto* i = n.as_integer();
        if (i == nullptr) wrong_type(n, path, valid);
        if (i->get() < lo) fail(path, fmt::format("{} is out of range", i->get()), valid);
        if (i->get() > hi)
            fail(path, fmt::format("{} is too large", i->get()),
                 fmt::format("an integer <= {}", hi));
        return i->get();
    }

    [[nodiscard]] bool boolean(const toml::node& n, const std::string& path) const {
        const auto* b = n.as_boolean();
        if (b == nullptr) wrong_type(n, path, "true or false");
        return b->get();
    }

    [[nodiscard]] std::string string(const toml::node& n, const std::string& path) const {
        const auto* s = n.as_string();
        if (s == nullptr) wrong_type(n, path, "a string");
        return s->get();
    }

    [[nodiscard]] std::string choice(const toml::node& n, const std::string& path,
                                     Keys options) const {
        const std::string valid = "one of " + join(options);
        const auto* s = n.as_string();
        if (s == nullptr) wrong_type(n, path, valid);
        if (std::find(options.begin(), options.end(), s->get()) == options.end())
            fail(path, fmt::format("unknown value \"{}\"", s->get()), valid);
        return s->get();
    }

    [[nodiscard]] const toml::table& table(const toml::node& n, const std::string& path) const {
        const auto* t = n.as_table();
        if (t == nullptr) wrong_type(n, path, "a table");
        return *t;
    }

    /// An array of exactly N finite numbers.
    template <int N>
    [[nodiscard]] Eigen::Matrix<real, N, 1> vector(const toml::node& n, const std::string& path,
                                                   const std::string& valid) const {
        const auto* a = n.as_array();
        if (a == nullptr) wrong_type(n, path, valid);
        if (a->size() != N) fail(path, fmt::format("has {} elements", a->size()), valid);
        Eigen::Matrix<real, N, 1> v;
        for (int i = 0; i < N; ++i)
            v[i] = number(*a->get(static_cast<std::size_t>(i)), fmt::format("{}[{}]", path, i + 1),
                          finite);
        return v;
    }

    /// Two corners [[lo...], [hi...]] of N numbers each, lo < hi on every axis.
    template <int N>
    [[nodiscard]] std::array<Eigen::Matrix<real, N, 1>, 2> corners(const toml::node& n,
                                                                   const std::string& path) const {
        const std::string valid = N == 3 ? "[[x0, y0, z0], [x1, y1, z1]] with x0 < x1, y0 < y1, "
                                           "z0 < z1"
                                         : "[[a0, b0], [a1, b1]] with a0 < a1, b0 < b1";
        const auto* a = n.as_array();
        if (a == nullptr) wrong_type(n, path, valid);
        if (a->size() != 2) fail(path, fmt::format("has {} elements", a->size()), valid);
        const std::array<Eigen::Matrix<real, N, 1>, 2> c{
            vector<N>(*a->get(0), path + "[1]", valid), vector<N>(*a->get(1), path + "[2]", valid)};
        if (!(c[0].array() < c[1].array()).all())
            fail(path, "the first corner is not below the second on every axis", valid);
        return c;
    }

private:
    std::string file_;
};

/// One TOML table of the case and its key path (empty for the root).
class Table {
public:
    Table(const Reader& reader, const toml::table& table, std::string path)
        : reader_(&reader), table_(&table), path_(std::move(path)) {}

    [[nodiscard]] const Reader& reader() const { return *reader_; }
    [[nodiscard]] const std::string& path() const { return path_; }
    [[nodiscard]] std::string key(std::string_view k) const {
        return path_.empty() ? std::string(k) : fmt::format("{}.{}", path_, k);
    }
    [[nodiscard]] const toml::node* get(std::string_view k) const { return table_->get(k); }
    [[nodiscard]] bool has(std::string_view k) const { return get(k) != nullptr; }

    [[noreturn]] void fail(std::string_view k, const std::string& problem,
                           const std::string& valid = {}) const {
        reader_->fail(key(k), problem, valid);
    }
    [[noreturn]] void fail_here(const std::string& problem, const std::string& valid = {}) const {
        reader_->fail(path_, problem, valid);
    }

    /// Every key of the table must be one of `keys`.
    void allow_only(Keys keys) const {
        for (auto&& [k, v] : *table_) {
            if (std::find(keys.begin(), keys.end(), k.str()) != keys.end()) continue;
            if (k.str() == "gravity" && !path_.empty())
                fail(k.str(), "gravity is a top-level key, but here it follows a [table] header",
                     "gravity = [gx, gy, gz] above the first [table] of the file");
            fail(k.str(), "unknown key", "one of " + join(keys));
        }
    }

    [[nodiscard]] const toml::node& required(std::string_view k, const std::string& valid) const {
        const toml::node* n = get(k);
        if (n == nullptr) fail(k, "missing required key", valid);
        return *n;
    }

    // Optional values: `out` keeps its default when the key is absent.
    void read(std::string_view k, const Range& range, real& out) const {
        if (const auto* n = get(k)) out = reader_->number(*n, key(k), range);
    }
    void read(std::string_view k, bool& out) const {
        if (const auto* n = get(k)) out = reader_->boolean(*n, key(k));
    }
    void read(std::string_view k, std::string& out) const {
        if (const auto* n = get(k)) out = reader_->string(*n, key(k));
    }
    void read(std::string_view k, Vec3& out) const {
        if (const auto* n = get(k)) out = reader_->vector<3>(*n, key(k), "an array of 3 numbers");
    }
    /// An integer in [lo, hi] (Reader::integer), stored as `Int`.
    template <typename Int>
    void read(std::string_view k, std::int64_t lo, std::int64_t hi, Int& out) const {
        if (const auto* n = get(k)) out = static_cast<Int>(reader_->integer(*n, key(k), lo, hi));
    }

    [[nodiscard]] real required_number(std::string_view k, const Range& range) const {
        return reader_->number(required(k, range.describe()), key(k), range);
    }
    [[nodiscard]] Vec3 required_vec3(std::string_view k) const {
        const std::string valid = "an array of 3 numbers";
        return reader_->vector<3>(required(k, valid), key(k), valid);
    }
    [[nodiscard]] std::string required_name(std::string_view k) const {
        std::string s = reader_->string(required(k, "a non-empty string"), key(k));
        if (s.empty()) fail(k, "is empty", "a non-empty string");
        return s;
    }
    [[nodiscard]] std::string required_choice(std::string_view k, Keys options) const {
        return reader_->choice(required(k, "one of " + join(options)), key(k), options);
    }

    [[nodiscard]] Table sub(std::string_view k) const {
        return {*reader_, reader_->table(required(k, "a table"), key(k)), key(k)};
    }
    [[nodiscard]] std::optional<Table> optional_sub(std::string_view k) const {
        if (!has(k)) return std::nullopt;
        return sub(k);
    }
    /// The entries of an array of tables [[k]], with paths k[1], k[2], ...
    [[nodiscard]] std::vector<Table> entries(std::string_view k) const {
        std::vector<Table> out;
        const toml::node* n = get(k);
        if (n == nullptr) return out;
        const auto* a = n->as_array();
        if (a == nullptr)
            reader_->wrong_type(*n, key(k), fmt::format("an array of tables [[{}]]", k));
        for (std::size_t i = 0; i < a->size(); ++i) {
            std::string p = fmt::format("{}[{}]", key(k), i + 1);
            out.emplace_back(*reader_, reader_->table(*a->get(i), p), p);
        }
        return out;
    }

    /// The keys of the table and their values in the order of the file: a toml::table keeps
    /// its keys sorted, so the order comes from where each value starts.
    [[nodiscard]] std::vector<std::pair<std::string, const toml::node*>> in_file_order() const {
        std::vector<std::pair<std::string, const toml::node*>> out;
        for (auto&& [k, v] : *table_) out.emplace_back(std::string(k.str()), &v);
        std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
            const toml::source_position pa = a.second->source().begin;
            const toml::source_position pb = b.second->source().begin;
            return pa.line != pb.line ? pa.line < pb.line : pa.column < pb.column;
        });
        return out;
    }

    /// The one key among `options` that the table holds; none or several is an error.
    [[nodiscard]] std::string_view one_of(Keys options, std::string_view what) const {
        std::vector<std::string_view> found;
        for (std::string_view k : options)
            if (has(k)) found.push_back(k);
        const std::string valid = "exactly one of " + join(options);
        if (found.empty()) fail_here(fmt::format("no {}", what), valid);
        if (found.size() > 1)
            fail_here(fmt::format("more than one {}: {} and {}", what, found[0], found[1]), valid);
        return found.front();
    }

private:
    const Reader* reader_;
    const toml::table* table_;
    std::string path_;
};

// --- values that several sections read ---------------------------------------------------------

/// A file named by key `k`: a relative path is taken from the case file's folder.
inline std::filesystem::path read_path(const Table& t, std::string_view k,
                                       const std::filesystem::path& folder) {
    const std::filesystem::path name = t.required_name(k);
    return name.is_absolute() ? name : folder / name;
}

inline index_t read_material_name(const Table& t, const model::MaterialTable& materials) {
    const std::string valid = "one of the declared materials: " + materials.names();
    const std::string name = t.reader().string(t.required("material", valid), t.key("material"));
    const index_t id = materials.find(name);
    if (id == invalid_index)
        t.fail("material", fmt::format("unknown material \"{}\"", name), valid);
    return id;
}

inline std::array<real, 2> read_point(const Table& t, std::string_view k) {
    const std::string valid = "an array [x, y] of 2 numbers";
    const auto p = t.reader().vector<2>(t.required(k, valid), t.key(k), valid);
    return {p[0], p[1]};
}

/// The surface mesh file named by key `mesh` (a relative path is taken from the case file's
/// folder), loaded; a file that cannot be read fails at that key.
inline model::MeshWall read_mesh(const Table& t, const std::filesystem::path& folder) {
    model::MeshWall w;
    w.file = read_path(t, "mesh", folder);
    try {
        w.surface = load_surface(w.file);
    } catch (const InputError& e) {
        t.fail("mesh", e.what());
    }
    return w;
}

} // namespace frana::io::case_toml
