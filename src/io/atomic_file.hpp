// io/atomic_file.hpp — files are written to a temporary name, flushed, then renamed, so that a
// failure never leaves a torn file or destroys the last good one.
#pragma once

#include <filesystem>
#include <string_view>

namespace srse {

/// Writes `bytes` to `path` atomically: `path.tmp.<pid>` in the same directory, fsync, rename.
/// Throws std::runtime_error "<path>: <why>"; on failure the previous file at `path` is intact
/// and the temporary is removed.
void write_file_atomically(const std::filesystem::path& path, std::string_view bytes);

}  // namespace srse
