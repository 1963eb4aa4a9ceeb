#pragma once
// Bad user input: names the file, the JSON path, the value found and what was expected.
// The CLI turns it into exit status 2, before anything is written.
#include <stdexcept>
#include <string>

namespace millopt::io {

class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::string path, const std::string& message)
      : std::runtime_error(file + ": " + (path.empty() ? "" : path + ": ") + message),
        file_(std::move(file)), path_(std::move(path)) {}
  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }

 private:
  std::string file_, path_;
};

}  // namespace millopt::io
