#pragma once
// FNV-1a, 64 bit: the one hash the project's files and ids use (a group's hardware signature,
// the service's state file checksum, the ingest's source id). Not cryptographic.
#include <cstddef>
#include <cstdint>

namespace fdi {

inline std::uint64_t fnv1a64(const void* data, std::size_t size) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  std::uint64_t h = 14695981039346656037ULL;
  for (std::size_t i = 0; i < size; ++i) {
    h ^= bytes[i];
    h *= 1099511628211ULL;
  }
  return h;
}

}  // namespace fdi
