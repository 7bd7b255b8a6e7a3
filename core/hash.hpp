// The project's one hash: 64-bit FNV-1a, over bytes in memory. Equal hashes of a state mean
// bitwise-equal states (World::state_hash); equal hashes of files, the same inputs (a sweep's
// identity). Not for security: a hostile file could be made to collide.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace softlab {

inline constexpr std::uint64_t kFnvOffset = 1469598103934665603ULL;

// Continues the hash `h` over `bytes` bytes at `data`.
[[nodiscard]] inline std::uint64_t fnv1a(const void* data, std::size_t bytes, std::uint64_t h = kFnvOffset) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t k = 0; k < bytes; ++k) h = (h ^ p[k]) * 1099511628211ULL;
  return h;
}

[[nodiscard]] inline std::uint64_t fnv1a(std::string_view text, std::uint64_t h = kFnvOffset) {
  return fnv1a(text.data(), text.size(), h);
}

}  // namespace softlab
