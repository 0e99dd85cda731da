#pragma once
// FNV-1a over the bit patterns of state values: equal hashes mean bit-identical states.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <string_view>

namespace adit {

class StateHasher {
 public:
  void add(std::uint64_t x);
  void add(double x);
  void add(std::string_view bytes);  // byte by byte (a file's contents)
  template <class Derived>
  void add(const Eigen::MatrixBase<Derived>& m) {
    for (Eigen::Index i = 0; i < m.size(); ++i) add(static_cast<double>(m.derived().coeff(i)));
  }
  std::uint64_t value() const { return h_; }

 private:
  std::uint64_t h_ = 0xcbf29ce484222325ull;
};

std::string hashHex(std::uint64_t h);

}  // namespace adit
