#include "common/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "common/bad_input.hpp"

namespace whirlbench::cli {
namespace {

constexpr std::size_t kBufferLimit = 1 << 20;

std::string errno_text() {
  return std::strerror(errno);
}

}  // namespace

AtomicFileWriter::AtomicFileWriter(std::filesystem::path path) : path_(std::move(path)) {
  if (path_.empty()) throw BadInput("output file: the path is empty");
  if (std::filesystem::is_directory(path_)) {
    throw BadInput("output file '" + path_.string() + "' is a directory");
  }
  std::filesystem::path dir = path_.parent_path();
  if (dir.empty()) dir = ".";
  // mkstemp wants a mutable template; the temporary file lives in the destination's directory so
  // that the final rename stays within one file system (and is therefore atomic).
  std::string temp_name = ".";
  temp_name.append(path_.filename().string());
  temp_name.append(".tmp.XXXXXX");
  const std::string pattern = (dir / temp_name).string();
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  fd_ = ::mkstemp(name.data());
  if (fd_ < 0) {
    throw BadInput("output file '" + path_.string() + "' cannot be created in '" + dir.string() +
                   "': " + errno_text());
  }
  temp_path_ = name.data();
  // mkstemp creates the file mode 0600; an output file should have the usual permissions.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::fchmod(fd_, static_cast<mode_t>(0666 & ~mask));
  buffer_.reserve(kBufferLimit);
}

AtomicFileWriter::~AtomicFileWriter() {
  if (!committed_) discard();
}

void AtomicFileWriter::discard() noexcept {
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
  if (!temp_path_.empty()) {
    ::unlink(temp_path_.c_str());
    temp_path_.clear();
  }
}

void AtomicFileWriter::write(std::string_view text) {
  if (committed_) throw std::logic_error("AtomicFileWriter: write after commit");
  buffer_.append(text);
  if (buffer_.size() >= kBufferLimit) flush_buffer();
}

void AtomicFileWriter::flush_buffer() {
  const char* p = buffer_.data();
  std::size_t left = buffer_.size();
  while (left > 0) {
    const ssize_t n = ::write(fd_, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error("writing '" + path_.string() + "': " + errno_text());
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  buffer_.clear();
}

void AtomicFileWriter::commit() {
  if (committed_) return;
  flush_buffer();
  if (::fsync(fd_) != 0)
    throw std::runtime_error("fsync '" + path_.string() + "': " + errno_text());
  if (::close(fd_) != 0) {
    fd_ = -1;
    throw std::runtime_error("closing '" + path_.string() + "': " + errno_text());
  }
  fd_ = -1;
  if (::rename(temp_path_.c_str(), path_.c_str()) != 0) {
    throw std::runtime_error("renaming onto '" + path_.string() + "': " + errno_text());
  }
  temp_path_.clear();
  committed_ = true;
  // Make the rename itself durable.
  std::filesystem::path dir = path_.parent_path();
  if (dir.empty()) dir = ".";
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

void write_file_atomically(const std::filesystem::path& path, std::string_view content) {
  AtomicFileWriter writer(path);
  writer.write(content);
  writer.commit();
}

}  // namespace whirlbench::cli
