// Compiled into the application: boot_layout.hpp's static_assert checks the linker limit CMake computed,
// and this one the hand-over area the application's .data is moved past.
#include "boot_layout.hpp"

#ifdef PSC_HANDOVER_BYTES
static_assert(PSC_HANDOVER_BYTES == BOOT_HANDOVER_BYTES && BOOT_HANDOVER_ADDR == 0x100,
              "bootloader/CMakeLists.txt's PSC_HANDOVER_BYTES disagrees with boot_layout.h");
#endif
