#pragma once
// FNV-1a, 64 bits (Fowler, Noll & Vo): the fingerprint of a model or scene file that a
// checkpoint or a saved film must match to be resumed. Not cryptographic.
#include <cstdint>
#include <string>

namespace folio {

inline uint64_t fnv1a_64(const std::string& bytes) {
    uint64_t h = 0xcbf29ce484222325ull;
    for (unsigned char c : bytes) {
        h ^= c;
        h *= 0x100000001b3ull;
    }
    return h;
}

}  // namespace folio
