#include "io/journal.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace millopt::io {

namespace {
void write_all(int fd, const std::string& s, const std::string& path) {
  std::size_t done = 0;
  while (done < s.size()) {
    const ssize_t n = ::write(fd, s.data() + done, s.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error("cannot write the journal " + path + ": " + std::strerror(errno));
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) throw std::runtime_error("cannot flush the journal " + path + ": " + std::strerror(errno));
}
}  // namespace

Journal::Journal(std::string path, const std::string& study_hash) : path_(std::move(path)) {
  const bool exists = std::filesystem::exists(path_);
  if (exists) {
    std::ifstream in(path_, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string text = ss.str();
    std::size_t start = 0, good_end = 0;
    bool header = true;
    while (start < text.size()) {
      const std::size_t nl = text.find('\n', start);
      if (nl == std::string::npos) {  // no newline: the write was cut short
        torn_ = true;
        break;
      }
      nlohmann::json j;
      try {
        j = nlohmann::json::parse(text.substr(start, nl - start));
      } catch (const nlohmann::json::exception&) {
        if (text.find('\n', nl + 1) != std::string::npos)
          throw std::runtime_error("journal " + path_ + " is damaged before its last line (byte " + std::to_string(start) + ")");
        torn_ = true;
        break;
      }
      if (header) {
        if (!j.contains("study_hash") || j["study_hash"] != study_hash)
          throw std::runtime_error("journal " + path_ + " belongs to another study (hash " +
                                   (j.contains("study_hash") ? j["study_hash"].dump() : std::string("none")) +
                                   ", this study " + study_hash + "): use another --out directory");
        header = false;
      } else {
        records_.push_back(std::move(j));
      }
      good_end = nl + 1;
      start = nl + 1;
    }
    if (torn_) std::filesystem::resize_file(path_, good_end);
    if (header && good_end == 0) {
      // An empty or torn-header journal: start it afresh.
      std::filesystem::resize_file(path_, 0);
    }
  }
  fd_ = ::open(path_.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error("cannot open the journal " + path_ + ": " + std::strerror(errno));
  if (std::filesystem::file_size(path_) == 0)
    write_all(fd_, nlohmann::json{{"study_hash", study_hash}, {"format", "millopt journal 1"}}.dump() + "\n", path_);
}

Journal::~Journal() {
  if (fd_ >= 0) ::close(fd_);
}

void Journal::append(const nlohmann::json& record) {
  write_all(fd_, record.dump() + "\n", path_);
  records_.push_back(record);
}

}  // namespace millopt::io
