// libFuzzer harness of the case file reader: any bytes given to io::parse_case must either
// give a CaseSpec or throw InputError (one line naming the file); anything else (another
// exception, a crash, a sanitizer report) is a bug. A crash found here becomes a test in
// tests/unit/io/test_case_toml.cpp.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/error.hpp"
#include "io/case_toml.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    try {
        const frana::model::CaseSpec spec = frana::io::parse_case(text, "/nonexistent/fuzz.toml");
        static_cast<void>(spec);
    } catch (const frana::InputError&) {
        // the expected answer to bad input
    }
    return 0;
}
