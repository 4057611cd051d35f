// io/atomic_file.hpp — files are written to a temporary name, flushed, then renamed, so that a
// failure never leaves a torn file or destroys the last good one; and outputs are checked
// before any work, so that srse never writes over something that is not its own file.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "io/cleanup.hpp"

namespace srse {

/// Where the bytes for `path` really go: `path` itself, or, when it is a symbolic link, the
/// file it points to (so that writing keeps the link). Throws std::runtime_error
/// "<path>: not a regular file" when that exists and is not a regular file (a device, a FIFO, a
/// socket, a directory): srse never replaces such a node.
std::filesystem::path output_target(const std::filesystem::path& path);

/// A file being written: bytes go to `<target>.tmp.<pid>` beside the target (registered with
/// io/cleanup.hpp, so an interruption removes it). commit() flushes it to disk and renames it
/// over the target; a PendingFile destroyed uncommitted removes its temporary. Errors are
/// std::runtime_error "<path>: <what>: <why>"; after one, the previous file at `path` is intact.
class PendingFile {
 public:
  explicit PendingFile(const std::filesystem::path& path);
  ~PendingFile();
  PendingFile(const PendingFile&) = delete;
  PendingFile& operator=(const PendingFile&) = delete;

  /// Writes (and fsyncs) `bytes` as the whole content of the temporary.
  void write(std::string_view bytes);
  /// Streams instead: appends `bytes` to the temporary, which stays open until commit() (a
  /// file too large to hold, written as it is made). Not mixed with write().
  void append(std::string_view bytes);
  /// Writes `bytes` over appended ones at `offset` (a length or checksum known only at the end).
  void overwrite(std::uint64_t offset, std::string_view bytes);
  /// Reads appended bytes back: up to `n` at `offset` into `out`; returns how many.
  std::size_t read(std::uint64_t offset, char* out, std::size_t n) const;
  /// Bytes appended so far.
  std::uint64_t size() const { return size_; }
  /// The temporary's name, for a child process that writes the file itself (gnuplot).
  const std::string& temporary() const { return tmp_; }
  /// fsyncs the temporary (again, in case a child wrote it) and renames it over the target.
  void commit();

 private:
  std::filesystem::path path_, target_;
  std::string tmp_;
  std::unique_ptr<CleanupGuard> guard_;
  bool committed_ = false;
  int fd_ = -1;  // open while streaming
  std::uint64_t size_ = 0;
};

/// A file of bytes spooled to disk and read back, never renamed into place (a part of a
/// streamed file that is made in parallel with what comes before it). It is created beside
/// `path` and its name is removed at once, so nothing is left behind however srse ends.
class ScratchFile {
 public:
  explicit ScratchFile(const std::filesystem::path& path);
  ~ScratchFile();
  ScratchFile(const ScratchFile&) = delete;
  ScratchFile& operator=(const ScratchFile&) = delete;
  void append(std::string_view bytes);
  std::size_t read(std::uint64_t offset, char* out, std::size_t n) const;
  std::uint64_t size() const { return size_; }

 private:
  std::filesystem::path path_;
  int fd_ = -1;
  std::uint64_t size_ = 0;
};

/// Writes `bytes` to `path` atomically (a PendingFile written and committed at once).
void write_file_atomically(const std::filesystem::path& path, std::string_view bytes);

/// Commits every file of a set, with SIGINT/SIGTERM/SIGHUP held back until the last rename:
/// an interruption leaves either all of the old files or all of the new ones. Then, in the same
/// block, removes `stale`: the files of an older set that the new one does not have (plots of
/// an older run beside a CSV written without them), each only when it is a regular file or a
/// symbolic link (the link itself), never a directory or a device.
void commit_all(const std::vector<PendingFile*>& files,
                const std::vector<std::filesystem::path>& stale = {});

/// Checks an output file before any work: `path` is not empty, is not an existing non-regular
/// file, and its directory exists and takes a new file (a probe file is created and removed).
/// Throws std::runtime_error "<label> <path>: <why>".
void check_output_file(const std::filesystem::path& path, const std::string& label);
/// check_output_file for an output that already exists (a file, or a link: its target's
/// directory must exist and take files); nothing for one that does not yet, whose directory
/// is checked on its own (check_output_directory, probe_output_directory).
void check_existing_output(const std::filesystem::path& path, const std::string& label);
/// Makes an output directory when the results are ready: creates it if needed, and probes that
/// a file can be created in it. Throws std::runtime_error "<label> <dir>: <why>".
void check_output_directory(const std::filesystem::path& dir, const std::string& label);
/// Checks an output directory before any work, creating nothing: it exists and takes a new file,
/// or the nearest part of its path that exists is a directory that does.
void probe_output_directory(const std::filesystem::path& dir, const std::string& label);

/// The files one command reads and writes. check() refuses (std::runtime_error) any output that
/// is the same file as an input or as another output: the same device and inode where both
/// exist, or the same path once symbolic links, "." and ".." are resolved.
class FileRoles {
 public:
  void input(std::string label, std::filesystem::path path);
  void output(std::string label, std::filesystem::path path);
  /// Marks `path` as both read and rewritten on purpose (`srse resume` keeps its checkpoint up
  /// to date): it is an input that the output of the same label may be.
  void rewritten(std::string label, std::filesystem::path path);
  void check() const;

 private:
  struct Role {
    std::string label;
    std::filesystem::path path;
    bool output;
  };
  std::vector<Role> roles_;
};

}  // namespace srse
