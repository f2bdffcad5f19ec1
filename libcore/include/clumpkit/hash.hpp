#pragma once
// FNV-1a, 64 bits: the one hash of clumpkit's fingerprints (files, spheres, piles, checkpoint
// owners and checksums). Not cryptographic: it tells computations and files apart.
#include <fmt/format.h>

#include <cstdint>
#include <string>
#include <string_view>

namespace clumpkit {

inline constexpr std::uint64_t fnv1a_basis = 0xcbf29ce484222325ULL;

// h = (h xor byte) * 0x100000001b3 over the bytes, from `h` (the basis, or a running hash).
inline std::uint64_t fnv1a(std::string_view bytes, std::uint64_t h = fnv1a_basis) {
  for (const char c : bytes) h = (h ^ static_cast<unsigned char>(c)) * 0x100000001b3ULL;
  return h;
}

inline std::string hex(std::uint64_t h) { return fmt::format("{:016x}", h); }

}  // namespace clumpkit
