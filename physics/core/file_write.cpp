#include "physics/core/file_write.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <streambuf>
#include <vector>

#include "physics/core/cleanup_on_signal.hpp"
#include "physics/core/error.hpp"

namespace telenano::core {

namespace fs = std::filesystem;

// A 64 KiB buffer in front of write(2) that remembers the first error.
class OutputFile::Buffer : public std::streambuf {
 public:
  explicit Buffer(int fd) : fd_(fd), data_(1 << 16) { setp(data_.data(), data_.data() + data_.size()); }
  int error() const { return error_; }
  bool drain() {
    const bool ok = put_direct(pbase(), std::size_t(pptr() - pbase()));
    setp(data_.data(), data_.data() + data_.size());
    return ok;
  }
  // Straight to the file, past the buffer (for large blocks).
  bool put_direct(const char* p, std::size_t left) {
    while (left > 0 && error_ == 0) {
      const ssize_t n = ::write(fd_, p, left);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        error_ = n < 0 ? errno : EIO;
        break;
      }
      p += n;
      left -= std::size_t(n);
    }
    return error_ == 0;
  }

 protected:
  int_type overflow(int_type ch) override {
    if (!drain()) return traits_type::eof();
    if (!traits_type::eq_int_type(ch, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(ch);
      pbump(1);
    }
    return traits_type::not_eof(ch);
  }
  int sync() override { return drain() ? 0 : -1; }

 private:
  int fd_;
  std::vector<char> data_;
  int error_ = 0;
};

namespace {

// ".NAME.<pid>-<n><t>.part" beside the target: unique per process and call.
std::string temp_name(const fs::path& target, int attempt) {
  static std::atomic<unsigned> counter{0};
  const auto t = std::chrono::steady_clock::now().time_since_epoch().count();
  const std::string stamp = std::to_string(::getpid()) + "-" + std::to_string(counter++) + "-" +
                            std::to_string((t ^ (attempt * 7919)) & 0xffffff);
  return (target.parent_path() / ("." + target.filename().string() + "." + stamp + ".part")).string();
}

}  // namespace

void OutputFile::fail(const std::string& what, int err) {
  const std::string reason = what + (err ? std::string(": ") + std::strerror(err) : std::string());
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  if (!temp_.empty()) ::unlink(temp_.c_str());
  temp_.clear();
  temp_guard_.reset();
  committed_ = true;  // nothing left to clean up
  throw FileError(path_, reason);
}

OutputFile::OutputFile(const std::string& path) : path_(path), target_(path) {
  if (path.empty()) throw FileError("''", "no output file name given");
  struct stat st {};
  const bool exists = ::stat(path.c_str(), &st) == 0;
  if (exists && S_ISDIR(st.st_mode)) throw FileError(path, "is a directory; give a file name to write");
  if (exists && !S_ISREG(st.st_mode)) {
    // A device, FIFO or socket: write to it as it is (O_NONBLOCK so that a
    // FIFO without a reader fails at once instead of waiting).
    fd_ = ::open(path.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC | O_NONBLOCK);
    if (fd_ < 0) {
      const int err = errno;
      if (err == ENXIO) fail("cannot open for writing: a FIFO with no reader", 0);
      fail("cannot open for writing", err);
    }
    ::fcntl(fd_, F_SETFL, ::fcntl(fd_, F_GETFL) & ~O_NONBLOCK);
  } else {
    std::error_code ec;
    if (exists) {
      // Replace the file a symlink points at, not the link.
      const fs::path real = fs::canonical(path, ec);
      if (!ec) target_ = real.string();
    }
    fs::path target(target_);
    if (target.filename().empty()) throw FileError(path, "names a folder; give a file name to write");
    if (target.parent_path().empty()) target = fs::path(".") / target;
    for (int attempt = 0; attempt < 100 && fd_ < 0; ++attempt) {
      temp_ = temp_name(target, attempt);
      fd_ = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC | O_NOCTTY, 0666);
      if (fd_ < 0 && errno != EEXIST) break;
    }
    if (fd_ < 0) {
      const int err = errno;
      temp_.clear();
      fail("cannot create the file in " + target.parent_path().string(), err);
    }
    temp_guard_ = std::make_unique<ScopedRemoval>(temp_);
    // An existing file keeps its permissions.
    if (exists) ::fchmod(fd_, st.st_mode & 07777);
  }
  buffer_ = std::make_unique<Buffer>(fd_);
  stream_ = std::make_unique<std::ostream>(buffer_.get());
}

OutputFile::~OutputFile() {
  if (committed_) return;
  stream_.reset();
  if (fd_ >= 0) ::close(fd_);
  if (!temp_.empty()) ::unlink(temp_.c_str());
}

std::ostream& OutputFile::stream() { return *stream_; }

void OutputFile::write(std::string_view bytes) {
  if (bytes.size() < (1u << 16)) {
    stream_->write(bytes.data(), std::streamsize(bytes.size()));
    return;
  }
  stream_->flush();
  if (buffer_->drain()) buffer_->put_direct(bytes.data(), bytes.size());
}

void OutputFile::commit() {
  if (committed_) throw FileError(path_, "written twice (internal)");
  stream_->flush();
  if (!buffer_->drain() || !*stream_) fail("write failed", buffer_->error() ? buffer_->error() : EIO);
  // fsync before replacing a file, so that a crash after the rename cannot
  // leave NAME empty where the old file was (a full disk or a failing
  // device may also only say so now). A NEW file skips it: no file existed,
  // so none can be lost; a crash may leave it short, as a crash during the
  // command would have left no file (docs/files.md, "Disks that fill").
  // Whether NAME exists is asked again now: another writer may have made it.
  struct stat now {};
  const bool replaces = ::stat(target_.c_str(), &now) == 0;
  if (!temp_.empty() && replaces && ::fsync(fd_) != 0) fail("write failed", errno);
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) fail("write failed", errno);
  if (!temp_.empty()) {
    if (::rename(temp_.c_str(), target_.c_str()) != 0) fail("cannot replace the file", errno);
    temp_.clear();
    temp_guard_.reset();  // the name is NAME's now: a signal must not remove it
    // (The folder is not fsync'ed: after a power cut NAME may be the old file,
    // but it is one file or the other, whole; the wait is not worth more.)
  }
  committed_ = true;
}

void write_file_atomically(const std::string& path, std::string_view bytes) {
  OutputFile out(path);
  out.write(bytes);
  out.commit();
}

void write_file_atomically(const std::string& path, std::span<const std::uint8_t> bytes) {
  write_file_atomically(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

}  // namespace telenano::core
