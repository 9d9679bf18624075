// The running state hash of a match (docs/DETERMINISM.md): xxHash64 over the raw bytes
// of the match state, fed every simulated second. A value type, so that a saved match
// carries its hash with it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>

namespace teamtune::simcore {

class StateHash {
 public:
  StateHash();
  ~StateHash();
  StateHash(const StateHash& other);
  StateHash& operator=(const StateHash& other);

  void add(const void* bytes, std::size_t size);
  template <class T>
  void add(const T& value) {
    add(&value, sizeof(T));
  }
  std::uint64_t digest() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace teamtune::simcore
