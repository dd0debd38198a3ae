// Where every subcommand's output goes: one helper, so that all of them treat files alike.
//
// - "-" is standard output, written in place.
// - A target that exists and is not a regular file (/dev/null, a FIFO, a terminal, a socket's
//   /dev/fd/N, anything under /proc such as /dev/fd/N and /dev/stdout) is opened and written in
//   place: replacing it would turn /dev/null into a regular file when run as root, or cut a reader
//   off a FIFO.
// - A regular file (or a name that does not exist yet) is written to a temporary file in the
//   directory of the real target (symlinks followed: the target is replaced, the link kept) and
//   renamed over it by commit(), with the target's permissions (and owner, where allowed). The
//   temporary's name is mkstemp's (unpredictable, created O_EXCL: a symlink planted in a shared
//   directory is never followed), and it is fsynced before the rename. Until then the old file is
//   untouched; on an error, an exception or SIGINT/SIGTERM/SIGHUP the temporary is removed.
// - A target the user may not write (a 0444 file, unless root) is refused as the shell's `>`
//   refuses it ("Permission denied"), although the rename would only need the directory.
// - Written in place and destroyed without commit() (an error is on its way): what is buffered
//   goes out first, so rows streamed before an input error reach stdout or a FIFO.
// Failures throw: opening -> std::invalid_argument ("--output: cannot write 'x': reason", exit 2),
// writing (a full disk, `> /dev/full`) -> std::runtime_error ("--output: writing 'x' failed: No
// space left on device", exit 1).
#pragma once

#include <string>
#include <string_view>

namespace inshape::cli {

class OutputFile {
 public:
  // `option` names the target in messages ("--output", "--csv", "standard output").
  OutputFile(const std::string& path, std::string option);
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;
  ~OutputFile();  // without commit(): closes, and removes the temporary file

  // Appends to the buffer, which goes out in blocks of 1 MiB.
  void write(std::string_view text) {
    buffer_.append(text);
    if (buffer_.size() >= kBlock) flush();
  }
  // For formatting straight into the buffer (fmt::format_to(std::back_inserter(buffer()), ...));
  // call flush_if_full() after.
  std::string& buffer() { return buffer_; }
  void flush_if_full() {
    if (buffer_.size() >= kBlock) flush();
  }
  // Writes out the rest, then closes (checking for errors) and renames a temporary into place.
  void commit();
  // True when the output is replaced atomically (a regular file), false when written in place.
  bool atomic() const { return !temp_.empty(); }

 private:
  static constexpr std::size_t kBlock = 1 << 20;
  void flush();
  [[noreturn]] void write_failed(int error);

  std::string option_, path_, target_, temp_;
  int fd_ = -1;
  int slot_ = -1;       // the signal handler's record of temp_ (output.cpp)
  bool owned_ = false;  // fd_ is ours to close (not stdout)
  std::string buffer_;
};

// The whole `text` to `path` ("-": standard output) through an OutputFile.
void write_output(const std::string& path, const std::string& option, std::string_view text);

}  // namespace inshape::cli
