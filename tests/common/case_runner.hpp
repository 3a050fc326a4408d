#pragma once
// Runs a case file through the driver of `frana run` for the verification tests, quietly, into
// the test's output folder; keeps the final state for the assertions.
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/parallel.hpp"
#include "sim/Simulation.hpp"
#include "sim/initial_state.hpp"

namespace frana::test {

struct CaseRun {
    std::unique_ptr<sim::Simulation> simulation;
    sim::RunSummary summary;
    model::ParticleCloud initial; ///< the cloud before the first step

    [[nodiscard]] const model::ParticleCloud& cloud() const { return simulation->cloud(); }
    /// Relative change of the kept volume of material k over the run.
    [[nodiscard]] real volume_change(index_t k = 0) const {
        return summary.volume_end.at(k) / summary.volume_start.at(k) - 1;
    }
};

inline std::filesystem::path test_output(const std::string& name) {
    return std::filesystem::path(FRANA_TEST_OUTPUT_DIR) / name;
}

/// The name (for run_case, test_output) of a run that the tests of one suite share:
/// `name`/the running test. CTest runs every test in a process of its own, two at a time, so
/// the tests of a suite each make the run, and in one folder they would remove and rewrite
/// each other's files (a probes.csv cut short read as NaN fronts).
inline std::string shared_run_name(const std::string& name) {
    const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
    return name + "/" + (test != nullptr ? test->name() : "run");
}

inline CaseRun run_case(const std::filesystem::path& case_file, const std::string& name,
                        std::optional<real> end_time = std::nullopt, int threads = 2) {
    const ThreadLimit limit(threads); // as `frana run --threads` does: TBB would use every core
    const auto out = test_output(name);
    std::filesystem::remove_all(out);
    auto state = sim::build_initial_state(case_file, threads);
    CaseRun run;
    run.initial = state.cloud;
    sim::RunOptions options;
    options.out = out;
    options.threads = threads;
    options.end_time = end_time;
    options.progress = false;
    run.simulation = std::make_unique<sim::Simulation>(
        std::move(state.spec), std::move(state.cloud), std::move(state.solids),
        std::move(state.mesher), options);
    run.summary = run.simulation->run();
    return run;
}

/// Writes `text` as a case file in the test's output folder and returns its path.
inline std::filesystem::path write_case(const std::string& name, const std::string& text) {
    const auto dir = test_output("cases");
    std::filesystem::create_directories(dir);
    const auto file = dir / (name + ".toml");
    std::ofstream(file) << text;
    return file;
}

/// The columns `names` of a CSV file with a header line (probes.csv, steps.csv).
inline std::vector<std::vector<real>> read_columns(const std::filesystem::path& file,
                                                   const std::vector<std::string>& names) {
    std::ifstream in(file);
    std::string line;
    std::getline(in, line);
    std::vector<std::string> header;
    {
        std::stringstream s(line);
        for (std::string c; std::getline(s, c, ',');) header.push_back(c);
    }
    std::vector<int> index;
    for (const auto& n : names)
        for (std::size_t k = 0; k < header.size(); ++k)
            if (header[k] == n) index.push_back(static_cast<int>(k));
    EXPECT_EQ(index.size(), names.size()) << file;
    std::vector<std::vector<real>> columns(names.size());
    while (std::getline(in, line)) {
        std::vector<real> row;
        std::stringstream s(line);
        for (std::string c; std::getline(s, c, ',');) row.push_back(std::stod(c));
        for (std::size_t k = 0; k < index.size(); ++k)
            columns[k].push_back(row.at(static_cast<std::size_t>(index[k])));
    }
    return columns;
}

/// Volume-weighted centroid of the moving nodes of material k.
inline Vec3 centroid(const model::ParticleCloud& c, index_t k = 0) {
    Vec3 s = Vec3::Zero();
    real v = 0;
    for (index_t i = 0; i < c.size(); ++i)
        if (!c.is_fixed(i) && c.material()[i] == k) {
            s += c.volume()[i] * c.position()[i];
            v += c.volume()[i];
        }
    return v > 0 ? Vec3(s / v) : Vec3(s);
}

} // namespace frana::test
