// SPDX-License-Identifier: MIT
// The project's one hash: 64-bit FNV-1a, over bytes in memory. Equal hashes of a state mean
// bitwise-equal states (World::state_hash); equal hashes of files, the same inputs (a sweep's
// identity). Not for security: a hostile file could be made to collide.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace softlab {

// The basis of every hash softlab has recorded (state hashes, sweep identities). It is a digit
// short of FNV's published offset basis, 14695981039346656037 (kFnvPublishedOffset, which the
// count gate's workloads start from); it hashes as well, and is kept so that every recorded state
// hash stays valid.
inline constexpr std::uint64_t kFnvOffset = 1469598103934665603ULL;
inline constexpr std::uint64_t kFnvPublishedOffset = 0xcbf29ce484222325ULL;

// Continues the hash `h` over `bytes` bytes at `data`.
[[nodiscard]] inline std::uint64_t fnv1a(const void* data, std::size_t bytes, std::uint64_t h = kFnvOffset) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t k = 0; k < bytes; ++k) h = (h ^ p[k]) * 1099511628211ULL;
  return h;
}

[[nodiscard]] inline std::uint64_t fnv1a(std::string_view text, std::uint64_t h = kFnvOffset) {
  return fnv1a(text.data(), text.size(), h);
}

// The same over the 8 bytes of v, lowest first (its bytes in memory on a little-endian machine),
// written on the value so that a loop over many of them keeps them in registers.
[[nodiscard]] inline std::uint64_t fnv1a_u64(std::uint64_t v, std::uint64_t h = kFnvOffset) {
  for (int b = 0; b < 8; ++b) h = (h ^ ((v >> (8 * b)) & 0xff)) * 1099511628211ULL;
  return h;
}

}  // namespace softlab
