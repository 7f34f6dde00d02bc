#include "vdt/mavlink/key_file.hpp"

#include <fcntl.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <string>
#include <utility>

#include "vdt/mavlink/error.hpp"

namespace vdt::mavlink {
namespace {

std::string errno_text() { return std::strerror(errno); }

// Closes a descriptor on every path out.
class Fd {
 public:
  explicit Fd(int fd) noexcept : fd_(fd) {}
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  [[nodiscard]] int get() const noexcept { return fd_; }
  int release() noexcept { return std::exchange(fd_, -1); }

 private:
  int fd_;
};

}  // namespace

SigningKey read_key_file(const std::filesystem::path& file) {
  struct stat st {};
  if (::stat(file.c_str(), &st) != 0) throw MavlinkError(file.string() + ": cannot read the signing key file: " + errno_text());
  if ((st.st_mode & (S_IRWXG | S_IRWXO)) != 0) {
    throw MavlinkError(file.string() + ": the signing key file must be readable by its owner only (chmod 600)");
  }
  std::ifstream in(file);
  if (!in) throw MavlinkError(file.string() + ": cannot read the signing key file");
  std::string hex;
  in >> hex;  // the first word
  try {
    SigningKey key = SigningKey::from_hex(hex);
    std::fill(hex.begin(), hex.end(), '0');
    return key;
  } catch (const MavlinkError& e) {
    std::fill(hex.begin(), hex.end(), '0');
    throw MavlinkError(file.string() + ": " + e.what());
  }
}

void write_key_file(const std::filesystem::path& file, const SigningKey& key) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::array<char, 2 * SigningKey::kSize + 1> text{};
  for (std::size_t i = 0; i < SigningKey::kSize; ++i) {
    text[2 * i] = kDigits[key.bytes()[i] >> 4U];
    text[2 * i + 1] = kDigits[key.bytes()[i] & 0x0FU];
  }
  text.back() = '\n';
  const std::filesystem::path tmp = file.string() + ".tmp";
  ::unlink(tmp.c_str());  // a leftover of a crash; O_EXCL below refuses anything else in its place
  Fd fd(::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC | O_NOFOLLOW, S_IRUSR | S_IWUSR));
  if (fd.get() < 0) throw MavlinkError(tmp.string() + ": cannot create the signing key file: " + errno_text());
  const bool written = ::fchmod(fd.get(), S_IRUSR | S_IWUSR) == 0 &&  // whatever the umask
                       ::write(fd.get(), text.data(), text.size()) == static_cast<ssize_t>(text.size()) &&
                       ::fsync(fd.get()) == 0;
  std::fill(text.begin(), text.end(), '0');
  const int raw = fd.release();
  if (::close(raw) != 0 || !written) {
    ::unlink(tmp.c_str());
    throw MavlinkError(tmp.string() + ": cannot write the signing key file: " + errno_text());
  }
  if (::rename(tmp.c_str(), file.c_str()) != 0) {
    const std::string why = errno_text();
    ::unlink(tmp.c_str());
    throw MavlinkError(file.string() + ": cannot replace the signing key file: " + why);
  }
}

SigningKey random_key() {
  std::array<std::uint8_t, SigningKey::kSize> bytes{};
  std::size_t got = 0;
  while (got < bytes.size()) {
    const ssize_t n = ::getrandom(bytes.data() + got, bytes.size() - got, 0);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw MavlinkError("cannot draw a signing key from getrandom: " + errno_text());
    }
    got += static_cast<std::size_t>(n);
  }
  SigningKey key(bytes);
  volatile std::uint8_t* p = bytes.data();
  for (std::size_t i = 0; i < bytes.size(); ++i) p[i] = 0;
  return key;
}

bool is_zero(const SigningKey& key) noexcept {
  return std::all_of(key.bytes().begin(), key.bytes().end(), [](std::uint8_t b) { return b == 0; });
}

}  // namespace vdt::mavlink
