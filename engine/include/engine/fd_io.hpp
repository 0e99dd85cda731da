#pragma once
// Whole reads and writes on a file descriptor, retried across signals (EINTR) and short
// counts: the one copy of the loop every caller otherwise writes for itself.
#include <cstddef>

namespace adit {

// Writes all n bytes; 0, or the errno of the first failure (EIO for a write of 0 bytes).
int writeAll(int fd, const void* data, std::size_t n);
// Reads exactly n bytes; false on an error or at the end of the file before n.
bool readAll(int fd, void* data, std::size_t n);

}  // namespace adit
