#include "engine/contact_state.hpp"

namespace clumpkit::dem {

ContactStore::ContactStore() : state_(std::make_unique<ContactState>()) {}
ContactStore::~ContactStore() = default;
ContactStore::ContactStore(const ContactStore& other) : state_(std::make_unique<ContactState>(*other.state_)) {}
ContactStore& ContactStore::operator=(const ContactStore& other) {
  if (this != &other) *state_ = *other.state_;
  return *this;
}
// A moved-from store keeps a state of its own (never null): it is swapped, not emptied.
ContactStore::ContactStore(ContactStore&& other) noexcept : state_(std::make_unique<ContactState>()) { state_.swap(other.state_); }
ContactStore& ContactStore::operator=(ContactStore&& other) noexcept {
  state_.swap(other.state_);
  return *this;
}

}  // namespace clumpkit::dem
