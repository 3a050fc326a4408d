#include <gtest/gtest.h>

#include "common/test_folder.hpp"

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "common/error_message.hpp"
#include "core/error.hpp"
#include "sim/growing_csv.hpp"

namespace {

namespace fs = std::filesystem;
using frana::sim::GrowingCsv;

std::string read(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write(const fs::path& file, const std::string& text) {
    std::ofstream(file, std::ios::binary) << text;
}

class GrowingCsvTest : public frana::test::TestFolder {};

TEST_F(GrowingCsvTest, GrowsUnderPartAndIsRenamedWhenClosed) {
    const fs::path file = dir_ / "probes.csv";
    GrowingCsv csv(file, "time,a");
    csv.write_line("0,1");
    EXPECT_FALSE(fs::exists(file));
    EXPECT_EQ(read(dir_ / "probes.csv.part"), "time,a\n0,1\n"); // flushed at every row
    csv.close();
    EXPECT_EQ(read(file), "time,a\n0,1\n");
    EXPECT_FALSE(fs::exists(dir_ / "probes.csv.part"));
}

TEST_F(GrowingCsvTest, ResumeKeepsRowsUpToTheTimeAndDropsACutLine) {
    const fs::path file = dir_ / "probes.csv";
    // What a crash leaves: rows past the checkpoint (t = 0.2), a malformed row, a cut line.
    write(dir_ / "probes.csv.part",
          "time,a,b\n0,1,2\n0.1,3,4\n0.2,5,nan\n0.30000000000000004,7,8\nbad,1,1\n0.1,9\n0.4,9,");
    GrowingCsv csv = GrowingCsv::resume(file, "time,a,b", 0, 0.2);
    EXPECT_TRUE(csv.found());
    EXPECT_EQ(csv.rows(), 3U);
    csv.write_line("0.3,6,6");
    csv.close();
    EXPECT_EQ(read(file), "time,a,b\n0,1,2\n0.1,3,4\n0.2,5,nan\n0.3,6,6\n");
}

TEST_F(GrowingCsvTest, ResumeTakesThePartFileOverAnOlderFinishedOne) {
    const fs::path file = dir_ / "steps.csv";
    write(file, "step,time\n1,0.1\n");
    write(dir_ / "steps.csv.part", "step,time\n1,0.1\n2,0.2\n3,0.3\n");
    GrowingCsv csv = GrowingCsv::resume(file, "step,time", 1, 0.2);
    csv.close();
    EXPECT_EQ(read(file), "step,time\n1,0.1\n2,0.2\n");
}

TEST_F(GrowingCsvTest, ResumeWithoutAFileStartsAfresh) {
    GrowingCsv csv = GrowingCsv::resume(dir_ / "probes.csv", "time,a", 0, 1.0);
    EXPECT_FALSE(csv.found());
    csv.close();
    EXPECT_EQ(read(dir_ / "probes.csv"), "time,a\n");
}

TEST_F(GrowingCsvTest, ResumeRefusesTheFileOfAnotherCase) {
    write(dir_ / "probes.csv", "time,other\n0,1\n");
    const std::string msg = frana::test::input_error_of(
        [&] { return GrowingCsv::resume(dir_ / "probes.csv", "time,a", 0, 1.0); });
    EXPECT_NE(msg.find("probes.csv: its header is not \"time,a\""), std::string::npos) << msg;
    EXPECT_EQ(read(dir_ / "probes.csv"), "time,other\n0,1\n"); // untouched
}

} // namespace
