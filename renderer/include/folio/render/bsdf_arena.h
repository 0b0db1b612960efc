#pragma once
// Storage for the BSDFs a material builds at one shading point (the idea of pbrt-v4's
// ScratchBuffer): a fixed buffer, no heap allocation per hit, the objects destroyed by clear().
// A material that blends or wraps BSDFs builds a few small objects here; what it returns is
// valid until the next clear().
#include <cstddef>
#include <new>
#include <utility>

#include "folio/bsdf.h"
#include "folio/check.h"

namespace folio::render {

class BsdfArena {
  public:
    BsdfArena() = default;
    BsdfArena(const BsdfArena&) = delete;
    BsdfArena& operator=(const BsdfArena&) = delete;
    ~BsdfArena() { clear(); }

    template <class T, class... Args> const T& make(Args&&... args) {
        static_assert(alignof(T) <= alignof(std::max_align_t));
        const size_t at = (m_used + alignof(T) - 1) / alignof(T) * alignof(T);
        FOLIO_CHECK(at + sizeof(T) <= kBytes && m_count < kObjects);
        T* object = new (m_bytes + at) T(std::forward<Args>(args)...);
        m_used = at + sizeof(T);
        m_objects[m_count++] = object;
        return *object;
    }

    void clear() {
        while (m_count > 0)
            m_objects[--m_count]->~Bsdf();
        m_used = 0;
    }

  private:
    static constexpr size_t kBytes = 4096;
    static constexpr int kObjects = 4;
    alignas(std::max_align_t) unsigned char m_bytes[kBytes];
    size_t m_used = 0;
    const Bsdf* m_objects[kObjects] = {};
    int m_count = 0;
};

}  // namespace folio::render
