#include "io/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

namespace srse {

namespace fs = std::filesystem;

namespace {

std::runtime_error error(const fs::path& path, const std::string& what, int err) {
  return std::runtime_error(path.string() + ": " + what + ": " + std::strerror(err));
}

void fsync_directory_of(const fs::path& file) {
  const fs::path dir = file.has_parent_path() ? file.parent_path() : fs::path(".");
  if (const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC); dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

// Writes all of `bytes` to `fd` and fsyncs it; returns 0 or an errno.
int write_all(int fd, std::string_view bytes) {
  std::size_t off = 0;
  while (off < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + off, bytes.size() - off);
    if (n < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    off += static_cast<std::size_t>(n);
  }
  return ::fsync(fd) != 0 ? errno : 0;
}

// pwrite()s all of `bytes` at `offset`; returns 0 or an errno.
int write_all_at(int fd, std::uint64_t offset, std::string_view bytes) {
  std::size_t off = 0;
  while (off < bytes.size()) {
    const ssize_t n = ::pwrite(fd, bytes.data() + off, bytes.size() - off, static_cast<off_t>(offset + off));
    if (n < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    off += static_cast<std::size_t>(n);
  }
  return 0;
}

// pread()s up to `n` bytes at `offset` (fewer only at the end of the file).
std::size_t read_at(int fd, const fs::path& path, std::uint64_t offset, char* out, std::size_t n) {
  std::size_t got = 0;
  while (got < n) {
    const ssize_t k = ::pread(fd, out + got, n - got, static_cast<off_t>(offset + got));
    if (k < 0 && errno == EINTR) continue;
    if (k < 0) throw error(path, "cannot read back", errno);
    if (k == 0) break;
    got += static_cast<std::size_t>(k);
  }
  return got;
}

// Creates `name` for reading and writing: O_EXCL with O_NOFOLLOW, so that a stale file of that
// name (a crashed srse with the same pid) is replaced, but a link planted there is never
// followed. Returns the descriptor or -1 (errno set).
int create_exclusive(const std::string& name, int flags) {
  int fd = ::open(name.c_str(), flags | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0 && errno == EEXIST) {
    ::unlink(name.c_str());
    fd = ::open(name.c_str(), flags | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  }
  return fd;
}

}  // namespace

fs::path output_target(const fs::path& path) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) return path;  // nothing there yet
  fs::path target = path;
  // Follow links one by one, so that a dangling one still names the file to create.
  for (int hops = 0; S_ISLNK(st.st_mode); ++hops) {
    std::error_code ec;
    const fs::path next = fs::read_symlink(target, ec);
    if (ec || hops == 40)
      throw std::runtime_error(path.string() + ": cannot resolve the symbolic link" +
                               (ec ? ": " + ec.message() : std::string(" (a loop)")));
    target = next.is_absolute() ? next : target.parent_path() / next;
    if (::lstat(target.c_str(), &st) != 0) return target;  // dangling: write what it names
  }
  if (!S_ISREG(st.st_mode)) throw std::runtime_error(path.string() + ": not a regular file");
  return target;
}

PendingFile::PendingFile(const fs::path& path) : path_(path), target_(output_target(path)) {
  tmp_ = target_.string() + ".tmp." + std::to_string(::getpid());
  guard_ = std::make_unique<CleanupGuard>(CleanupGuard::TemporaryFile{}, tmp_);
  const int fd = create_exclusive(tmp_, O_WRONLY);
  if (fd < 0) throw error(path_, "cannot write", errno);
  ::close(fd);
}

PendingFile::~PendingFile() {
  if (fd_ >= 0) ::close(fd_);
  if (!committed_) ::unlink(tmp_.c_str());
}

void PendingFile::append(std::string_view bytes) {
  if (fd_ < 0) {
    fd_ = ::open(tmp_.c_str(), O_RDWR | O_TRUNC | O_NOFOLLOW | O_CLOEXEC);
    if (fd_ < 0) throw error(path_, "cannot write", errno);
  }
  if (const int err = write_all_at(fd_, size_, bytes); err != 0) throw error(path_, "write failed", err);
  size_ += bytes.size();
}

void PendingFile::overwrite(std::uint64_t offset, std::string_view bytes) {
  if (fd_ < 0 || offset > size_ || bytes.size() > size_ - offset)
    throw std::logic_error("PendingFile::overwrite: beyond the bytes appended");
  if (const int err = write_all_at(fd_, offset, bytes); err != 0) throw error(path_, "write failed", err);
}

std::size_t PendingFile::read(std::uint64_t offset, char* out, std::size_t n) const {
  if (fd_ < 0) return 0;
  return read_at(fd_, path_, offset, out, n);
}

void PendingFile::write(std::string_view bytes) {
  const int fd = ::open(tmp_.c_str(), O_WRONLY | O_TRUNC | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) throw error(path_, "cannot write", errno);
  const int err = write_all(fd, bytes);
  const int close_err = ::close(fd) != 0 ? errno : 0;
  if (err != 0) throw error(path_, "write failed", err);
  if (close_err != 0) throw error(path_, "close failed", close_err);
}

void PendingFile::commit() {
  const int fd = fd_ >= 0 ? fd_ : ::open(tmp_.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) throw error(path_, "cannot reopen the temporary file", errno);
  fd_ = -1;
  const int err = ::fsync(fd) != 0 ? errno : 0;
  const int close_err = ::close(fd) != 0 ? errno : 0;
  if (err != 0) throw error(path_, "fsync failed", err);
  if (close_err != 0) throw error(path_, "close failed", close_err);
  // Checked again at the last moment: the node may have been replaced since the start.
  (void)output_target(path_);
  if (::rename(tmp_.c_str(), target_.c_str()) != 0) throw error(path_, "rename failed", errno);
  committed_ = true;
  fsync_directory_of(target_);  // the rename itself is durable only once the directory is
}

ScratchFile::ScratchFile(const fs::path& path) : path_(path) {
  const std::string name = output_target(path).string() + ".scratch." + std::to_string(::getpid());
  {
    CleanupGuard guard(CleanupGuard::TemporaryFile{}, name);  // until the name is gone
    fd_ = create_exclusive(name, O_RDWR);
    if (fd_ < 0) throw error(path_, "cannot write", errno);
    ::unlink(name.c_str());
  }
}

ScratchFile::~ScratchFile() { ::close(fd_); }

void ScratchFile::append(std::string_view bytes) {
  if (const int err = write_all_at(fd_, size_, bytes); err != 0) throw error(path_, "write failed", err);
  size_ += bytes.size();
}

std::size_t ScratchFile::read(std::uint64_t offset, char* out, std::size_t n) const {
  return read_at(fd_, path_, offset, out, n);
}

void write_file_atomically(const fs::path& path, std::string_view bytes) {
  PendingFile f(path);
  f.write(bytes);
  f.commit();
}

void commit_all(const std::vector<PendingFile*>& files, const std::vector<fs::path>& stale) {
  SignalBlock block;
  for (PendingFile* f : files) f->commit();
  for (const auto& f : stale) {
    struct stat st {};
    if (::lstat(f.c_str(), &st) == 0 && (S_ISREG(st.st_mode) || S_ISLNK(st.st_mode))) ::unlink(f.c_str());
  }
}

namespace {

// Creates and removes a probe file in `dir`; returns 0 or the errno of the failure.
int probe_directory(const fs::path& dir) {
  const std::string probe = (dir / (".srse-probe." + std::to_string(::getpid()))).string();
  CleanupGuard guard(CleanupGuard::TemporaryFile{}, probe);
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) return errno;
  ::close(fd);
  ::unlink(probe.c_str());
  return 0;
}

}  // namespace

void check_output_directory(const fs::path& dir, const std::string& label) {
  const std::string what = label + " " + dir.string();
  if (dir.empty()) throw std::runtime_error(label + ": must not be empty");
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir, ec))
    throw std::runtime_error(what + ": cannot create directory: " +
                             (ec ? ec.message() : std::string("not a directory")));
  if (const int err = probe_directory(dir); err != 0)
    throw std::runtime_error(what + ": cannot write in it: " + std::strerror(err));
}

void probe_output_directory(const fs::path& dir, const std::string& label) {
  const std::string what = label + " " + dir.string();
  if (dir.empty()) throw std::runtime_error(label + ": must not be empty");
  // The nearest part of the path that exists must be a directory in which srse can create
  // what is missing; nothing is created here.
  fs::path existing = fs::absolute(dir);
  std::error_code ec;
  // symlink_status: a dangling link exists (and is not a directory to create things in).
  while (!fs::exists(fs::symlink_status(existing, ec)) && existing.has_relative_path())
    existing = existing.parent_path();
  if (!fs::is_directory(existing, ec))
    throw std::runtime_error(what + ": cannot create directory: " + existing.string() +
                             " is not a directory");
  if (const int err = probe_directory(existing); err != 0)
    throw std::runtime_error(what + (existing == fs::absolute(dir) ? ": cannot write in it: "
                                                                   : ": cannot create directory in " +
                                                                         existing.string() + ": ") +
                             std::strerror(err));
}

void check_output_file(const fs::path& path, const std::string& label) {
  if (path.empty()) throw std::runtime_error(label + ": must not be empty");
  fs::path target;
  try {
    target = output_target(path);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(label + " " + e.what());
  }
  std::error_code ec;
  if (target.filename().empty() || fs::is_directory(target, ec))
    throw std::runtime_error(label + " " + path.string() + ": not a regular file");
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  if (!fs::is_directory(dir, ec))
    throw std::runtime_error(label + " " + path.string() +
                             (target == path ? ": no such directory " + dir.string()
                                             : ": a symbolic link to " + target.string() + ", in " +
                                                   dir.string() + (fs::exists(dir, ec) ? ", which is not a directory"
                                                                                : ", which does not exist")));
  if (const int err = probe_directory(dir); err != 0)
    throw std::runtime_error(label + " " + path.string() + ": cannot write in " + dir.string() +
                             ": " + std::strerror(err));
}

void check_existing_output(const fs::path& path, const std::string& label) {
  struct stat st {};
  if (!path.empty() && ::lstat(path.c_str(), &st) == 0) check_output_file(path, label);
}

void FileRoles::input(std::string label, fs::path path) {
  roles_.push_back({std::move(label), std::move(path), false});
}
void FileRoles::output(std::string label, fs::path path) {
  roles_.push_back({std::move(label), std::move(path), true});
}
void FileRoles::rewritten(std::string label, fs::path path) { output(std::move(label), std::move(path)); }

namespace {

bool same_file(const fs::path& a, const fs::path& b) {
  struct stat sa {}, sb {};
  if (::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0)
    return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
  std::error_code ea, eb;
  const fs::path ca = fs::weakly_canonical(fs::absolute(a, ea), ea);
  const fs::path cb = fs::weakly_canonical(fs::absolute(b, eb), eb);
  return !ea && !eb && ca == cb;
}

}  // namespace

void FileRoles::check() const {
  // Each pair once; the role named first in the message is the output registered later, so
  // that "--record X: is the same file as --checkpoint X" blames the option the user added.
  for (std::size_t i = 0; i < roles_.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      const Role& later = roles_[i];
      const Role& earlier = roles_[j];
      if ((!later.output && !earlier.output) || later.path.empty() || earlier.path.empty()) continue;
      if (!same_file(later.path, earlier.path)) continue;
      const Role& out = later.output ? later : earlier;
      const Role& other = later.output ? earlier : later;
      throw std::runtime_error(out.label + " " + out.path.string() + ": is the same file as " +
                               other.label + " " + other.path.string() +
                               (other.output ? "" : " (an input); refusing to overwrite it"));
    }
  }
}

}  // namespace srse
