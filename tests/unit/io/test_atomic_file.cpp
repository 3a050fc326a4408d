#include <gtest/gtest.h>

#include "common/test_folder.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>

#include "common/error_message.hpp"
#include "core/error.hpp"
#include "io/atomic_file.hpp"

namespace fs = std::filesystem;
using frana::InputError;
using frana::io::temporary_path;
using frana::io::write_atomically;
using frana::io::write_text_atomically;

namespace {

class AtomicFile : public frana::test::TestFolder {
protected:
    [[nodiscard]] std::vector<std::string> listing() const {
        std::vector<std::string> names;
        for (const auto& entry : fs::directory_iterator(dir_))
            names.push_back(entry.path().filename().string());
        std::sort(names.begin(), names.end());
        return names;
    }
};

std::string read_text(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

struct WriterFailed : std::runtime_error {
    using std::runtime_error::runtime_error;
};

} // namespace

TEST_F(AtomicFile, TemporaryPathIsAHiddenSiblingFreshAtEachCall) {
    const fs::path target = dir_ / "results.pvd";
    const fs::path a = temporary_path(target);
    const fs::path b = temporary_path(target);
    EXPECT_EQ(a.parent_path(), target.parent_path());
    EXPECT_EQ(a.filename().string().rfind(".results.pvd.tmp.", 0), 0U) << a;
    EXPECT_NE(a.string().find(std::to_string(::getpid())), std::string::npos) << a;
    EXPECT_NE(a, target);
    EXPECT_NE(a, b);
}

TEST_F(AtomicFile, TextIsWrittenExactlyAndNoTemporaryRemains) {
    const fs::path target = dir_ / "summary.json";
    constexpr char bytes[] = "{\"a\": 1}\n\0binary\r\n"; // an embedded NUL and CRLF
    const std::string text(bytes, sizeof(bytes) - 1);
    write_text_atomically(target, text);
    EXPECT_EQ(read_text(target), text);
    EXPECT_EQ(listing(), std::vector<std::string>{"summary.json"});
}

TEST_F(AtomicFile, ExistingTargetIsReplacedOnlyWhenTheWriteIsComplete) {
    const fs::path target = dir_ / "probes.csv";
    write_text_atomically(target, "old\n");
    write_atomically(target, [&](const fs::path& tmp) {
        std::ofstream(tmp) << "new\n";
        EXPECT_EQ(read_text(target), "old\n"); // a reader still sees the complete old file
    });
    EXPECT_EQ(read_text(target), "new\n");
    EXPECT_EQ(listing(), std::vector<std::string>{"probes.csv"});
}

TEST_F(AtomicFile, ThrowingWriterLeavesNeitherTargetNorTemporary) {
    const fs::path target = dir_ / "step_00001.vtu";
    EXPECT_THROW(write_atomically(target,
                                  [](const fs::path& tmp) {
                                      std::ofstream(tmp) << "half a file";
                                      throw WriterFailed("disk full");
                                  }),
                 WriterFailed);
    EXPECT_FALSE(fs::exists(target));
    EXPECT_TRUE(listing().empty());
}

TEST_F(AtomicFile, ThrowingWriterLeavesExistingTargetUntouched) {
    const fs::path target = dir_ / "results.pvd";
    write_text_atomically(target, "complete old content");
    EXPECT_THROW(write_atomically(target,
                                  [](const fs::path& tmp) {
                                      std::ofstream(tmp) << "partial";
                                      throw WriterFailed("interrupted");
                                  }),
                 WriterFailed);
    EXPECT_EQ(read_text(target), "complete old content");
    EXPECT_EQ(listing(), std::vector<std::string>{"results.pvd"});
}

TEST_F(AtomicFile, MissingParentFoldersAreCreated) {
    const fs::path target = dir_ / "OUT" / "vtk" / "step_00000.vtu";
    write_text_atomically(target, "x");
    EXPECT_EQ(read_text(target), "x");
}

TEST_F(AtomicFile, ParentThatIsARegularFileThrowsInputErrorNamingTheTarget) {
    const fs::path blocker = dir_ / "not_a_folder";
    write_text_atomically(blocker, "I am a file");
    const fs::path target = blocker / "sub" / "out.txt";
    const std::string what =
        frana::test::input_error_of([&] { write_text_atomically(target, "x"); });
    EXPECT_EQ(what.rfind(target.string() + ": cannot write (", 0), 0U) << what;
    EXPECT_EQ(what.back(), ')') << what;
    EXPECT_EQ(read_text(blocker), "I am a file");
    EXPECT_EQ(listing(), std::vector<std::string>{"not_a_folder"});
}

TEST_F(AtomicFile, ParentThatIsARegularFileFailsBeforeCallingTheWriter) {
    const fs::path blocker = dir_ / "plain";
    write_text_atomically(blocker, "");
    bool called = false;
    EXPECT_THROW(write_atomically(blocker / "out.vtu", [&](const fs::path&) { called = true; }),
                 InputError);
    EXPECT_FALSE(called);
}

TEST_F(AtomicFile, WriterThatCreatesNoFileThrowsInputError) {
    const fs::path target = dir_ / "never_written.txt";
    EXPECT_THROW(write_atomically(target, [](const fs::path&) {}), InputError);
    EXPECT_FALSE(fs::exists(target));
    EXPECT_TRUE(listing().empty());
}

TEST_F(AtomicFile, TargetThatIsAFolderThrowsInputErrorAndCleansUp) {
    const fs::path target = dir_ / "vtk";
    fs::create_directories(target / "inside");
    EXPECT_THROW(write_text_atomically(target, "x"), InputError);
    EXPECT_TRUE(fs::is_directory(target / "inside"));
    EXPECT_EQ(listing(), std::vector<std::string>{"vtk"});
}
