#pragma once
// What the GIS harnesses share: the fuzz input as a file the gis/ readers open. The readers
// check that the named file exists on disk before GDAL opens it, so a GDAL in-memory file
// (/vsimem/) would be refused before GDAL sees it: the input goes to a file of fixed name in a
// folder of its own on a memory file system (/dev/shm when there is one), removed again after
// each input.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace frana::fuzz {

/// A folder of this process's own, made on first use and removed when the process exits.
inline const std::filesystem::path& scratch_dir() {
    static const std::filesystem::path dir = [] {
        std::string pattern =
            std::filesystem::is_directory("/dev/shm")
                ? "/dev/shm/frana_fuzz_XXXXXX"
                : (std::filesystem::temp_directory_path() / "frana_fuzz_XXXXXX").string();
        if (mkdtemp(pattern.data()) == nullptr) std::abort();
        return std::filesystem::path(pattern);
    }();
    static const bool cleanup = [] {
        return std::atexit([] {
                   std::error_code ec;
                   std::filesystem::remove_all(dir, ec);
               }) == 0;
    }();
    static_cast<void>(cleanup);
    return dir;
}

/// The input bytes as the file `name` in scratch_dir(); removed when this goes out of scope.
class InputFile {
public:
    InputFile(const std::uint8_t* data, std::size_t size, const std::string& name)
        : path_(scratch_dir() / name) {
        std::FILE* f = std::fopen(path_.c_str(), "wb");
        if (f == nullptr) std::abort();
        if (size > 0 && std::fwrite(data, 1, size, f) != size) std::abort();
        std::fclose(f);
    }
    InputFile(const InputFile&) = delete;
    InputFile& operator=(const InputFile&) = delete;
    ~InputFile() {
        std::error_code ec;
        std::filesystem::remove(path_, ec);
    }
    [[nodiscard]] const std::filesystem::path& path() const { return path_; }

private:
    std::filesystem::path path_;
};

} // namespace frana::fuzz
