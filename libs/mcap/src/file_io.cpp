#include "file_io.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "vdt/mcap/error.hpp"

namespace vdt::mcap::detail {

namespace {
std::string errno_text(const char* call) {
  return std::string(call) + ": " + std::strerror(errno);
}
}  // namespace

void UniqueFd::reset() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

int UniqueFd::close_checked() {
  const int r = fd_ >= 0 ? ::close(fd_) : 0;
  fd_ = -1;
  return r;
}

OutputFile::OutputFile(std::string path) : path_(std::move(path)) {
  fd_ = UniqueFd(::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644));
  if (fd_.get() < 0) throw McapError(ErrorKind::kIo, path_, 0, errno_text("open for writing"));
}

void OutputFile::write_all(std::span<const std::uint8_t> bytes) {
  if (!is_open()) throw McapError(ErrorKind::kIo, path_, written_, "write after close");
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_.get(), bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw McapError(ErrorKind::kIo, path_, written_ + done, errno_text("write"));
    }
    done += static_cast<std::size_t>(n);
  }
  written_ += done;
}

void OutputFile::datasync() {
  if (is_open() && ::fdatasync(fd_.get()) != 0)
    throw McapError(ErrorKind::kIo, path_, written_, errno_text("fdatasync"));
}

void OutputFile::close() {
  if (is_open() && fd_.close_checked() != 0)
    throw McapError(ErrorKind::kIo, path_, written_, errno_text("close"));
}

InputFile::InputFile(std::string path) : path_(std::move(path)) {
  fd_ = UniqueFd(::open(path_.c_str(), O_RDONLY | O_CLOEXEC));
  if (fd_.get() < 0) throw McapError(ErrorKind::kIo, path_, 0, errno_text("open for reading"));
  struct stat st {};
  if (::fstat(fd_.get(), &st) != 0) throw McapError(ErrorKind::kIo, path_, 0, errno_text("fstat"));
  if (!S_ISREG(st.st_mode)) throw McapError(ErrorKind::kIo, path_, 0, "not a regular file");
  size_ = static_cast<std::uint64_t>(st.st_size);
}

void InputFile::read_exact(std::uint64_t offset, std::span<std::uint8_t> dst, const char* what) const {
  if (offset > size_ || dst.size() > size_ - offset)
    throw McapError(ErrorKind::kTruncated, path_, offset,
                    std::string(what) + " needs " + std::to_string(dst.size()) + " bytes, file has " +
                        std::to_string(offset > size_ ? 0 : size_ - offset) + " left");
  std::size_t done = 0;
  while (done < dst.size()) {
    const ssize_t n =
        ::pread(fd_.get(), dst.data() + done, dst.size() - done, static_cast<off_t>(offset + done));
    if (n < 0) {
      if (errno == EINTR) continue;
      throw McapError(ErrorKind::kIo, path_, offset + done, errno_text("pread"));
    }
    if (n == 0)
      throw McapError(ErrorKind::kTruncated, path_, offset + done,
                      std::string(what) + ": file shrank while reading");
    done += static_cast<std::size_t>(n);
  }
}

Bytes InputFile::read(std::uint64_t offset, std::uint64_t n, const char* what) const {
  if (offset > size_ || n > size_ - offset)
    throw McapError(ErrorKind::kTruncated, path_, offset,
                    std::string(what) + " needs " + std::to_string(n) + " bytes, file has " +
                        std::to_string(offset > size_ ? 0 : size_ - offset) + " left");
  Bytes b(static_cast<std::size_t>(n));
  read_exact(offset, b, what);
  return b;
}

}  // namespace vdt::mcap::detail
