#pragma once
// Results are written whole or not at all: to a temporary file in the same directory, flushed,
// then renamed over the target (rename is atomic on POSIX file systems).
#include <string>

namespace millopt::io {

// Writes `content` to `path` atomically. Throws std::runtime_error naming the path on failure.
void write_file_atomically(const std::string& path, const std::string& content);

inline constexpr unsigned long long min_free_bytes = 16ull << 20;

// Creates the directory (and parents) and checks that it can be written and that its file
// system has min_free_bytes free; throws std::runtime_error with a clear message otherwise.
// Call before any work starts.
void prepare_output_directory(const std::string& dir);

}  // namespace millopt::io
