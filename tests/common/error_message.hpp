#pragma once
// Bad input raises an InputError whose message is one line naming where the problem is: the
// file, then the key ("FILE: KEY: what is wrong"). The tests read that message with
// input_error_of and check its start with expect_one_line_at.
#include <string>
#include <utility>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.hpp"

namespace frana::test {

/// What input_error_of returns when the call raised no InputError.
inline const std::string no_input_error = "<no error>";

/// The message of the InputError that calling `f` raises, or no_input_error when it raises
/// none. Any other exception goes through (and fails the test).
template <typename F>
std::string input_error_of(F&& f) {
    try {
        static_cast<void>(std::forward<F>(f)());
    } catch (const InputError& e) {
        return e.what();
    }
    return no_input_error;
}

/// `message` starts with "`where`: " (the file, or "FILE: KEY") and is one line.
inline void expect_one_line_at(const std::string& message, const std::string& where) {
    EXPECT_THAT(message, ::testing::StartsWith(where + ": "));
    EXPECT_THAT(message, ::testing::Not(::testing::HasSubstr("\n")));
}

} // namespace frana::test
