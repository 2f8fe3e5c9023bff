// The C++ view of boot_layout.h (the numbers live there, shared with the assembler bootloader).
#pragma once
#include <stddef.h>
#include <stdint.h>

#include "boot_layout.h"

namespace boot {

constexpr uint16_t kPageBytes = SPM_PAGESIZE;  // 64 (ATmega88), 128 (ATmega168)
constexpr uint16_t kBootStart = uint16_t(BOOT_START);
constexpr uint16_t kRecordAddr = uint16_t(BOOT_RECORD_ADDR);
constexpr uint16_t kAppLimit = uint16_t(BOOT_APP_LIMIT);
#ifdef PSC_APP_LIMIT  // the linker's limit for the application, computed by bootloader/CMakeLists.txt
static_assert(PSC_APP_LIMIT == kAppLimit, "CMake's flash/page table disagrees with avr-libc's device header");
#endif

struct Record {
    uint16_t magic, length, crc;
};
static_assert(offsetof(Record, length) == BOOT_RECORD_LENGTH && offsetof(Record, crc) == BOOT_RECORD_CRC, "record");

struct Handover {
    uint16_t marker;
    uint8_t cause;
};
static_assert(offsetof(Handover, cause) == BOOT_HANDOVER_CAUSE && sizeof(Handover) <= BOOT_HANDOVER_BYTES, "hand-over");

constexpr uint16_t kHandoverAddr = BOOT_HANDOVER_ADDR;
constexpr uint16_t kMarker = BOOT_MARKER;
constexpr uint16_t kListening = BOOT_LISTENING;
constexpr uint8_t kUploaded = BOOT_UPLOADED;
constexpr uint8_t kRequested = BOOT_REQUESTED;

}  // namespace boot
