#pragma once
// A CSV file that grows by one row per time step (probes.csv, steps.csv). Rewriting the whole
// file at every step to rename it into place would cost O(steps^2), so the file grows under
// NAME.part instead and is renamed to NAME when the run closes it (completed, stopped or
// diverged): a reader never takes a growing or crash-cut file for a finished one.
//
// Crash safety: every row is one write of a complete line followed by a flush, so after a crash
// NAME.part holds complete rows and at most one cut line at its end. A resumed run (resume())
// keeps the complete rows up to the checkpoint's time and drops the rest, so the file continues
// without duplicates or gaps.
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace frana::sim {

class GrowingCsv {
public:
    /// Starts NAME.part afresh with `header` (without '\n') as its first line. Throws
    /// InputError "NAME.part: cannot write (REASON)".
    GrowingCsv(std::filesystem::path target, std::string_view header);

    /// Continues the file of an earlier run: NAME.part if it exists (a run that did not close
    /// it), else NAME. Keeps its complete rows (as many fields as `header`) whose field number
    /// `time_column` (0-based) reads as a number <= `until`, drops every other row, and goes on
    /// appending to NAME.part. If neither file exists, starts afresh as the constructor does
    /// (found() is then false). Throws InputError "FILE: ..." if the file's header is not
    /// `header` (another case wrote it) or it cannot be read or rewritten.
    static GrowingCsv resume(std::filesystem::path target, std::string_view header,
                             std::size_t time_column, double until);

    GrowingCsv(GrowingCsv&&) = default;
    GrowingCsv& operator=(GrowingCsv&&) = delete;
    GrowingCsv(const GrowingCsv&) = delete;
    GrowingCsv& operator=(const GrowingCsv&) = delete;
    /// Closes if still open, ignoring errors (the .part file then stays for inspection).
    ~GrowingCsv();

    /// Appends `line` and '\n' and flushes. Throws InputError "NAME.part: cannot write" if the
    /// write fails (disk full, file removed).
    void write_line(std::string_view line);

    /// Closes NAME.part and renames it to NAME. Throws InputError if that fails.
    void close();

    [[nodiscard]] bool found() const { return found_; }      ///< resume() found a file
    [[nodiscard]] std::size_t rows() const { return rows_; } ///< rows after the header
    [[nodiscard]] const std::filesystem::path& part() const { return part_; }

private:
    GrowingCsv() = default;
    void open_for_append();

    std::filesystem::path target_, part_;
    std::ofstream out_;
    bool found_ = false;
    std::size_t rows_ = 0;
};

} // namespace frana::sim
