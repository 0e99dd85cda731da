#pragma once
// Shared memory for the step's images (a Unix socket only): adit writes each step's depth and
// RGB bytes into a sealed memfd that the client mapped once, and the step names offsets in it
// instead of carrying the bytes. In lockstep the region is free again when the client has
// answered, so every step writes from offset 0; what does not fit goes inline. The client's
// view is read-only, and the file is sealed against shrinking and growing, so a client can
// neither fault adit's writes nor change the size it mapped.
#include <cstddef>
#include <cstdint>

namespace adit::protocol {

class SharedImages {
 public:
  // adit's side: a new file of `bytes` (ProtocolError if the kernel refuses).
  static SharedImages create(std::size_t bytes);
  // The client's side: maps the descriptor that came with ToClient.images (takes ownership).
  // Throws ProtocolError if it is not a sealed file of the announced size.
  static SharedImages map(int fd, std::size_t announced_bytes);

  SharedImages() = default;
  SharedImages(SharedImages&& o) noexcept;
  SharedImages& operator=(SharedImages&& o) noexcept;
  SharedImages(const SharedImages&) = delete;
  SharedImages& operator=(const SharedImages&) = delete;
  ~SharedImages();

  int fd() const { return fd_; }
  std::size_t bytes() const { return bytes_; }
  bool writable() const { return writable_; }
  std::uint8_t* data() { return writable_ ? data_ : nullptr; }
  const std::uint8_t* data() const { return data_; }

  // adit's side, per step: reset() then place() each image; place() returns the offset or
  // -1 when the rest of the region is too small.
  void reset() { used_ = 0; }
  long long place(const void* bytes, std::size_t n);

 private:
  void release();  // unmaps and closes
  int fd_ = -1;
  std::uint8_t* data_ = nullptr;
  std::size_t bytes_ = 0, used_ = 0;
  bool writable_ = false;
};

}  // namespace adit::protocol
