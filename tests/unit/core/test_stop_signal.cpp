#include <gtest/gtest.h>

#include <csignal>
#include <cstdlib>

#include "core/stop_signal.hpp"

namespace {

using frana::clear_stop_request;
using frana::install_stop_handlers;
using frana::stop_requested;
using frana::stop_signal;

TEST(StopSignal, FirstSigtermOnlyRequestsAStop) {
    clear_stop_request();
    install_stop_handlers();
    EXPECT_FALSE(stop_requested());
    std::raise(SIGTERM);
    EXPECT_TRUE(stop_requested());
    EXPECT_EQ(stop_signal(), SIGTERM);
    clear_stop_request();
    EXPECT_FALSE(stop_requested());
    std::signal(SIGTERM, SIG_DFL);
    std::signal(SIGINT, SIG_DFL);
}

TEST(StopSignal, RequestStopWithoutASignalHasNoSignalNumber) {
    clear_stop_request();
    frana::request_stop();
    EXPECT_TRUE(stop_requested());
    EXPECT_EQ(stop_signal(), 0);
    clear_stop_request();
}

TEST(StopSignalDeathTest, SecondSigintTerminatesWithTheSignal) {
    GTEST_FLAG_SET(death_test_style, "threadsafe");
    EXPECT_EXIT(
        {
            clear_stop_request();
            install_stop_handlers();
            std::raise(SIGINT);
            if (!stop_requested()) std::exit(1);
            std::raise(SIGINT);
            std::exit(0); // not reached: the second signal kills
        },
        ::testing::KilledBySignal(SIGINT), "stopping after the current step");
}

} // namespace
