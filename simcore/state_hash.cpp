#include "simcore/state_hash.h"

#include <xxhash.h>

#include <stdexcept>

namespace teamtune::simcore {

struct StateHash::Impl {
  XXH64_state_t* state = XXH64_createState();
  Impl() {
    if (state == nullptr) throw std::bad_alloc();
    XXH64_reset(state, 0);
  }
  ~Impl() { XXH64_freeState(state); }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
};

StateHash::StateHash() : impl_(std::make_unique<Impl>()) {}
StateHash::~StateHash() = default;

StateHash::StateHash(const StateHash& other) : impl_(std::make_unique<Impl>()) {
  XXH64_copyState(impl_->state, other.impl_->state);
}

StateHash& StateHash::operator=(const StateHash& other) {
  if (this != &other) XXH64_copyState(impl_->state, other.impl_->state);
  return *this;
}

void StateHash::add(const void* bytes, std::size_t size) { XXH64_update(impl_->state, bytes, size); }

std::uint64_t StateHash::digest() const { return XXH64_digest(impl_->state); }

}  // namespace teamtune::simcore
