#pragma once
// What a World shows of its contact bookkeeping: the history records that checkpoints carry
// (neighbour_list.hpp reads and restores them), and the handle World holds its bookkeeping by.
// The bookkeeping itself (the Verlet list, its histories and the force loop's work arrays) is
// libdem's own: libdem/src/contact_state.hpp.
#include <Eigen/Dense>

#include <cstdint>
#include <memory>

namespace clumpkit::dem {

// Contact history in a form independent of the list layout (checkpoints, restores).
// Sphere pair i < j: a = i, b = j. Sphere i on a wall feature: a = i | wall_bit, b = the feature key.
struct HistoryRecord {
  static constexpr std::uint64_t wall_bit = std::uint64_t(1) << 63;
  std::uint64_t a = 0, b = 0;
  Eigen::Vector3d shear = Eigen::Vector3d::Zero(), roll = Eigen::Vector3d::Zero();
  bool operator==(const HistoryRecord&) const = default;
};

struct ContactState;  // libdem/src/contact_state.hpp

// Owns a World's ContactState; copying a World copies it (a deep copy), moving moves it.
class ContactStore {
 public:
  ContactStore();
  ~ContactStore();
  ContactStore(const ContactStore& other);
  ContactStore& operator=(const ContactStore& other);
  ContactStore(ContactStore&&) noexcept;
  ContactStore& operator=(ContactStore&&) noexcept;

  ContactState& operator*() { return *state_; }
  const ContactState& operator*() const { return *state_; }
  ContactState* operator->() { return state_.get(); }
  const ContactState* operator->() const { return state_.get(); }

 private:
  std::unique_ptr<ContactState> state_;  // never null
};

}  // namespace clumpkit::dem
