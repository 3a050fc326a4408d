#pragma once
// A fresh folder per test, FRANA_TEST_OUTPUT_DIR/SUITE/TEST.PID, removed when the test passes
// and kept for inspection when it fails.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include <unistd.h>

namespace frana::test {

class TestFolder : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = std::filesystem::path(FRANA_TEST_OUTPUT_DIR) / info->test_suite_name() /
               (std::string(info->name()) + "." + std::to_string(::getpid()));
        std::filesystem::remove_all(dir_);
        std::filesystem::create_directories(dir_);
    }
    void TearDown() override {
        if (!HasFailure()) std::filesystem::remove_all(dir_);
    }
    std::filesystem::path dir_;
};

} // namespace frana::test
