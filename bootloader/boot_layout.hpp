// The C++ view of boot_layout.h (the numbers live there, shared with the assembler bootloader): what the
// application uses to enter the bootloader (drivers/bootloader.cpp), and the check of the linker limit.
#pragma once
#include <stddef.h>
#include <stdint.h>

#include "boot_layout.h"

namespace boot {

constexpr uint16_t kBootStart = uint16_t(BOOT_START);
#ifdef PSC_APP_LIMIT  // the linker's limit for the application, computed by bootloader/CMakeLists.txt
static_assert(PSC_APP_LIMIT == uint16_t(BOOT_APP_LIMIT), "CMake's flash/page table disagrees with avr-libc's device header");
#endif

struct Handover {
    uint16_t marker;
    uint8_t cause;
};
static_assert(offsetof(Handover, cause) == BOOT_HANDOVER_CAUSE && sizeof(Handover) <= BOOT_HANDOVER_BYTES, "hand-over");

constexpr uint16_t kHandoverAddr = BOOT_HANDOVER_ADDR;
constexpr uint16_t kMarker = BOOT_MARKER;

}  // namespace boot
