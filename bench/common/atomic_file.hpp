// Output files appear whole or not at all: the content goes to a temporary file in the same
// directory, is flushed to disk (fsync), and is renamed over the destination only on commit().
// A writer destroyed without commit() (an exception, bad input found late) removes its temporary
// file and leaves the destination untouched.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace whirlbench::cli {

class AtomicFileWriter {
 public:
  // Creates the temporary file next to `path`. Throws BadInput (common/bad_input.hpp) naming the
  // path when the directory does not exist or cannot be written.
  explicit AtomicFileWriter(std::filesystem::path path);
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

  void write(std::string_view text);
  AtomicFileWriter& operator<<(std::string_view text) {
    write(text);
    return *this;
  }

  // Flushes, fsyncs, renames the temporary file onto the destination and fsyncs the directory.
  // Throws std::runtime_error on an I/O failure (the destination is then untouched).
  void commit();

  const std::filesystem::path& path() const { return path_; }

 private:
  void flush_buffer();
  void discard() noexcept;

  std::filesystem::path path_;
  std::filesystem::path temp_path_;
  int fd_ = -1;
  std::string buffer_;
  bool committed_ = false;
  int slot_ = -1;  // the temporary file's slot for the signal handler (install_temp_file_cleanup)
};

// Removes every temporary file of a live AtomicFileWriter when the process is ended by SIGINT,
// SIGTERM, SIGHUP or SIGPIPE, then ends it by the same signal (its default action). Installed
// once by the executable's main(); a command that handles a signal itself (the runner's graceful
// interrupt) restores this handler afterwards. At most 64 writers at once are covered (the
// commands hold one or two).
void install_temp_file_cleanup();

// Writes the whole content atomically (AtomicFileWriter, then commit()).
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

}  // namespace whirlbench::cli
