#include "sim/growing_csv.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <iterator>
#include <string>
#include <system_error>
#include <vector>

#include <fmt/format.h>

#include "core/error.hpp"
#include "io/atomic_file.hpp"

namespace frana::sim {

namespace fs = std::filesystem;

namespace {

fs::path part_path(const fs::path& target) {
    fs::path part = target;
    part += ".part";
    return part;
}

/// Field number `k` of a CSV line without quoting (frana writes none).
std::string_view field(std::string_view line, std::size_t k) {
    for (std::size_t i = 0; i < k; ++i) {
        const std::size_t comma = line.find(',');
        if (comma == std::string_view::npos) return {};
        line.remove_prefix(comma + 1);
    }
    return line.substr(0, line.find(','));
}

bool number_at_most(std::string_view text, double limit) {
    double value = 0;
    const char* last = text.data() + text.size();
    const auto [ptr, error] = std::from_chars(text.data(), last, value);
    return error == std::errc{} && ptr == last && value <= limit;
}

} // namespace

GrowingCsv::GrowingCsv(fs::path target, std::string_view header)
    : target_(std::move(target)), part_(part_path(target_)) {
    io::write_text_atomically(part_, std::string(header) + "\n");
    open_for_append();
}

GrowingCsv GrowingCsv::resume(fs::path target, std::string_view header, std::size_t time_column,
                              double until) {
    const fs::path part = part_path(target);
    std::error_code ec;
    const fs::path source =
        fs::exists(part, ec) ? part : (fs::exists(target, ec) ? target : fs::path());
    if (source.empty()) {
        GrowingCsv fresh(std::move(target), header);
        return fresh;
    }
    std::ifstream in(source, std::ios::binary);
    if (!in) throw InputError(fmt::format("{}: cannot read", source.string()));
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::size_t header_end = text.find('\n');
    if (header_end == std::string::npos || std::string_view(text).substr(0, header_end) != header)
        throw InputError(fmt::format("{}: its header is not \"{}\": the file belongs to another "
                                     "case; move it away to resume",
                                     source.string(), header));
    const auto fields = static_cast<std::size_t>(std::count(header.begin(), header.end(), ',')) + 1;

    std::string kept(header);
    kept += '\n';
    std::size_t rows = 0;
    for (std::size_t at = header_end + 1; at < text.size();) {
        const std::size_t end = text.find('\n', at);
        if (end == std::string::npos) break; // a line cut by a crash
        const std::string_view line = std::string_view(text).substr(at, end - at);
        at = end + 1;
        const auto n = static_cast<std::size_t>(std::count(line.begin(), line.end(), ',')) + 1;
        if (n != fields || !number_at_most(field(line, time_column), until)) continue;
        kept.append(line);
        kept += '\n';
        ++rows;
    }

    GrowingCsv csv;
    csv.target_ = std::move(target);
    csv.part_ = part;
    io::write_text_atomically(csv.part_, kept);
    csv.open_for_append();
    csv.found_ = true;
    csv.rows_ = rows;
    return csv;
}

GrowingCsv::~GrowingCsv() {
    try {
        close();
    } catch (...) { // a destructor must not throw; the .part file stays for inspection
    }
}

void GrowingCsv::open_for_append() {
    out_.open(part_, std::ios::binary | std::ios::app);
    if (!out_)
        throw InputError(
            fmt::format("{}: cannot write ({})", part_.string(), std::strerror(errno)));
}

void GrowingCsv::write_line(std::string_view line) {
    std::string text(line);
    text += '\n';
    out_.write(text.data(), static_cast<std::streamsize>(text.size()));
    out_.flush();
    if (!out_)
        throw InputError(
            fmt::format("{}: cannot write ({})", part_.string(), std::strerror(errno)));
    ++rows_;
}

void GrowingCsv::close() {
    if (!out_.is_open()) return;
    out_.close();
    if (out_.fail())
        throw InputError(
            fmt::format("{}: cannot write ({})", part_.string(), std::strerror(errno)));
    std::error_code ec;
    fs::rename(part_, target_, ec);
    if (ec) throw InputError(fmt::format("{}: cannot write ({})", target_.string(), ec.message()));
}

} // namespace frana::sim
