#include "protocol/shared_images.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>
#include <utility>

#include "protocol/channel.hpp"

namespace adit::protocol {
namespace {

[[noreturn]] void fail(const std::string& what) {
  throw ProtocolError("shared images: " + what + " (" + std::strerror(errno) + ")");
}

constexpr int kSeals = F_SEAL_SHRINK | F_SEAL_GROW | F_SEAL_SEAL;

}  // namespace

SharedImages SharedImages::create(std::size_t bytes) {
  SharedImages s;
  s.fd_ = ::memfd_create("adit-images", MFD_CLOEXEC | MFD_ALLOW_SEALING);
  if (s.fd_ < 0) fail("memfd_create");
  if (::ftruncate(s.fd_, static_cast<off_t>(bytes)) != 0) fail("ftruncate");
  if (::fcntl(s.fd_, F_ADD_SEALS, kSeals) != 0) fail("sealing");
  void* p = ::mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_SHARED, s.fd_, 0);
  if (p == MAP_FAILED) fail("mmap");
  s.data_ = static_cast<std::uint8_t*>(p);
  s.bytes_ = bytes;
  s.writable_ = true;
  return s;
}

SharedImages SharedImages::map(int fd, std::size_t announced_bytes) {
  SharedImages s;
  s.fd_ = fd;
  if (fd < 0) throw ProtocolError("shared images: the images message came without a file descriptor");
  struct stat st {};
  if (::fstat(fd, &st) != 0) fail("fstat");
  if (static_cast<std::size_t>(st.st_size) != announced_bytes || announced_bytes == 0)
    throw ProtocolError("shared images: a file of " + std::to_string(st.st_size) + " bytes, announced as " +
                        std::to_string(announced_bytes));
  const int seals = ::fcntl(fd, F_GET_SEALS);
  if (seals < 0 || (seals & (F_SEAL_SHRINK | F_SEAL_GROW)) != (F_SEAL_SHRINK | F_SEAL_GROW))
    throw ProtocolError("shared images: the file is not sealed against resizing");
  void* p = ::mmap(nullptr, announced_bytes, PROT_READ, MAP_SHARED, fd, 0);
  if (p == MAP_FAILED) fail("mmap");
  s.data_ = static_cast<std::uint8_t*>(p);
  s.bytes_ = announced_bytes;
  return s;
}

SharedImages::SharedImages(SharedImages&& o) noexcept { *this = std::move(o); }

SharedImages& SharedImages::operator=(SharedImages&& o) noexcept {
  if (this != &o) {
    release();
    fd_ = std::exchange(o.fd_, -1);
    data_ = std::exchange(o.data_, nullptr);
    bytes_ = std::exchange(o.bytes_, 0);
    used_ = std::exchange(o.used_, 0);
    writable_ = std::exchange(o.writable_, false);
  }
  return *this;
}

SharedImages::~SharedImages() { release(); }

void SharedImages::release() {
  if (data_ != nullptr) ::munmap(data_, bytes_);
  if (fd_ >= 0) ::close(fd_);
  data_ = nullptr;
  fd_ = -1;
}

long long SharedImages::place(const void* bytes, std::size_t n) {
  if (!writable_ || n > bytes_ - used_) return -1;
  const std::size_t at = used_;
  std::memcpy(data_ + at, bytes, n);
  used_ += (n + 63) & ~std::size_t{63};  // each image on its own cache line
  if (used_ > bytes_) used_ = bytes_;
  return static_cast<long long>(at);
}

}  // namespace adit::protocol
