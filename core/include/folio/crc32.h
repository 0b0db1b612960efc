#pragma once
// CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320): the checksum of .gbrdf tables and of
// the saved state files (state_file.h).
#include <cstddef>
#include <cstdint>

namespace folio {

uint32_t crc32(const void* data, size_t size, uint32_t crc = 0);

}  // namespace folio
