#include "common/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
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

// The temporary files of the live writers, for the signal handler (which may only read these
// slots and call unlink). A slot is free (0), being written (1) or holds a path (2).
constexpr int kSlots = 64;
constexpr std::size_t kPathBytes = 4096;
// Constant-initialised (zero, in .bss): a dynamic initialiser would touch all 64 slots' pages at
// every start-up, whatever the command.
struct TempSlot {
  std::atomic<int> state{0};
  char path[kPathBytes]{};
};
constinit TempSlot g_slots[kSlots]{};

int register_temp(const std::string& path) {
  if (path.size() >= kPathBytes) return -1;
  for (int i = 0; i < kSlots; ++i) {
    int expected = 0;
    if (g_slots[i].state.compare_exchange_strong(expected, 1)) {
      std::memcpy(g_slots[i].path, path.c_str(), path.size() + 1);
      g_slots[i].state.store(2);
      return i;
    }
  }
  return -1;
}

void unregister_temp(int slot) {
  if (slot >= 0) g_slots[slot].state.store(0);
}

extern "C" void remove_temp_files_and_die(int sig) {
  for (auto& slot : g_slots) {
    if (slot.state.load() == 2) ::unlink(slot.path);
  }
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

}  // namespace

AtomicFileWriter::AtomicFileWriter(std::filesystem::path path) : path_(std::move(path)) {
  if (path_.empty()) throw BadInput("output file: the path is empty");
  if (std::filesystem::is_directory(path_)) {
    throw BadInput("output file '" + path_.string() + "' is a directory");
  }
  // The temporary file is renamed over the destination: an existing device, pipe or socket
  // (/dev/full, /dev/stdout) would be replaced by a regular file, so it is refused.
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(path_, ec);  // follows links
  if (!ec && std::filesystem::exists(st) && !std::filesystem::is_regular_file(st)) {
    const char* kind = std::filesystem::is_character_file(st) ? "a character device"
                       : std::filesystem::is_block_file(st)   ? "a block device"
                       : std::filesystem::is_fifo(st)         ? "a pipe"
                       : std::filesystem::is_socket(st)       ? "a socket"
                                                              : "not a file";
    throw BadInput("output file '" + path_.string() + "' is " + kind +
                   ", not a regular file (outputs are written whole: a temporary file renamed "
                   "over the destination)");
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
  slot_ = register_temp(temp_path_.string());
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
  unregister_temp(slot_);
  slot_ = -1;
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
  unregister_temp(slot_);
  slot_ = -1;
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

void install_temp_file_cleanup() {
  struct sigaction sa {};
  sa.sa_handler = remove_temp_files_and_die;
  sigemptyset(&sa.sa_mask);
  for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGPIPE}) {
    struct sigaction old {};
    sigaction(sig, nullptr, &old);
    if (old.sa_handler == SIG_IGN) continue;  // ignored by the parent (nohup): keep it so
    sigaction(sig, &sa, nullptr);
  }
}

void write_file_atomically(const std::filesystem::path& path, std::string_view content) {
  AtomicFileWriter writer(path);
  writer.write(content);
  writer.commit();
}

}  // namespace whirlbench::cli
