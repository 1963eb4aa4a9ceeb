#pragma once
// Results are written whole or not at all: to a temporary file in the same directory, flushed,
// then renamed over the target (rename is atomic on POSIX file systems).
#include <string>

namespace millopt::io {

// Writes `content` to `path` atomically. Throws std::runtime_error naming the path on failure.
void write_file_atomically(const std::string& path, const std::string& content);

// Creates the directory (and parents) and checks that it can be written; throws
// std::runtime_error with a clear message otherwise. Call before any work starts.
void prepare_output_directory(const std::string& dir);

}  // namespace millopt::io
