#pragma once

// Thin RAII wrappers over POSIX file descriptors: the writer needs write(2)/fdatasync(2) without stdio
// buffering (so a closed chunk is in the kernel the moment write() returns), the reader needs pread(2).

#include <cstdint>
#include <span>
#include <string>

#include "vdt/mcap/records.hpp"

namespace vdt::mcap::detail {

class UniqueFd {
 public:
  UniqueFd() = default;
  explicit UniqueFd(int fd) : fd_(fd) {}
  ~UniqueFd() { reset(); }
  UniqueFd(const UniqueFd&) = delete;
  UniqueFd& operator=(const UniqueFd&) = delete;
  UniqueFd(UniqueFd&& o) noexcept : fd_(o.release()) {}
  UniqueFd& operator=(UniqueFd&& o) noexcept {
    if (this != &o) {
      reset();
      fd_ = o.release();
    }
    return *this;
  }
  int get() const { return fd_; }
  int release() {
    const int f = fd_;
    fd_ = -1;
    return f;
  }
  void reset();  // closes, ignoring errors (the owner that cares calls close_checked)
  int close_checked();

 private:
  int fd_ = -1;
};

class OutputFile {
 public:
  explicit OutputFile(std::string path);  // creates or truncates
  void write_all(std::span<const std::uint8_t> bytes);
  void datasync();
  void close();
  bool is_open() const { return fd_.get() >= 0; }
  std::uint64_t bytes_written() const { return written_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  UniqueFd fd_;
  std::uint64_t written_ = 0;
};

class InputFile {
 public:
  explicit InputFile(std::string path);
  std::uint64_t size() const { return size_; }
  // Throws McapError(kTruncated) if [offset, offset + n) is not inside the file; `what` names the field.
  void read_exact(std::uint64_t offset, std::span<std::uint8_t> dst, const char* what) const;
  Bytes read(std::uint64_t offset, std::uint64_t n, const char* what) const;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  UniqueFd fd_;
  std::uint64_t size_ = 0;
};

}  // namespace vdt::mcap::detail
