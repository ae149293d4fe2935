// Binary state files for checkpoints: a killed run restarts from the last checkpoint and finishes
// bit for bit as if it had not stopped, so everything a step reads is written, in the machine's
// native byte order (a checkpoint is for resuming on the machine that wrote it, not for exchange).
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <cstring>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace dem {

class StateWriter {
public:
  explicit StateWriter(std::ostream& out) : out_(out) {}
  template <class T>
  void value(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    out_.write(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  void value(const Eigen::Vector3d& v) { out_.write(reinterpret_cast<const char*>(v.data()), 3 * sizeof(double)); }
  void value(const std::string& s) {
    value(static_cast<std::uint64_t>(s.size()));
    out_.write(s.data(), static_cast<std::streamsize>(s.size()));
  }
  template <class T>
  void values(const std::vector<T>& v) {
    value(static_cast<std::uint64_t>(v.size()));
    if constexpr (std::is_same_v<T, Eigen::Vector3d>) {
      for (const auto& x : v) value(x);
    } else {
      static_assert(std::is_trivially_copyable_v<T>);
      out_.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(T)));
    }
  }
  // A tag before each block makes a file of another layout fail loudly, not load garbage.
  void tag(const char* name) { value(std::string(name)); }

private:
  std::ostream& out_;
};

class StateReader {
public:
  explicit StateReader(std::istream& in) : in_(in) {}
  template <class T>
  void value(T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    read(&v, sizeof(T));
  }
  void value(Eigen::Vector3d& v) { read(v.data(), 3 * sizeof(double)); }
  void value(std::string& s) {
    std::uint64_t n = 0;
    value(n);
    if (n > (1u << 20)) throw std::runtime_error("checkpoint: corrupt string length");
    s.resize(n);
    read(s.data(), n);
  }
  template <class T>
  void values(std::vector<T>& v) {
    std::uint64_t n = 0;
    value(n);
    if (n > (std::uint64_t(1) << 34) / sizeof(T)) throw std::runtime_error("checkpoint: corrupt array length");
    v.resize(n);
    if constexpr (std::is_same_v<T, Eigen::Vector3d>) {
      for (auto& x : v) value(x);
    } else {
      static_assert(std::is_trivially_copyable_v<T>);
      read(v.data(), n * sizeof(T));
    }
  }
  void tag(const char* name) {
    std::string s;
    value(s);
    if (s != name) throw std::runtime_error(std::string("checkpoint: expected block '") + name + "', found '" + s + "'");
  }

private:
  void read(void* p, std::size_t n) {
    in_.read(reinterpret_cast<char*>(p), static_cast<std::streamsize>(n));
    if (!in_) throw std::runtime_error("checkpoint: file ends early (truncated or of another version)");
  }
  std::istream& in_;
};

}  // namespace dem
