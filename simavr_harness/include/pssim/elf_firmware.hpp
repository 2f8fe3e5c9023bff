// An elf_firmware_t for libsimavr 1.6's elf_read_firmware that frees, when it goes, what that reader
// malloc'ed: the flash image, .eeprom, .fuse, .lock and one block per symbol. simavr 1.6 has no call for
// it, and avr_load_firmware copies what the chip keeps (without this the ELF fuzz target grew by ~100 B an
// input, 1.4 GB at 10^7). The symbols stay when libsimavr was built with tracing (the chip's trace_data is
// set): avr_load_firmware's code-line table then points into them.
#pragma once
#include <simavr/sim_avr.h>
#include <simavr/sim_elf.h>

#include <cstdlib>
#include <cstring>

namespace pssim {

class ElfFirmware {
public:
    // For loading into `avr` (already made and initialised).
    explicit ElfFirmware(const avr_t& avr) : keep_symbols_(avr.trace_data != nullptr) {
        std::memset(&fw_, 0, sizeof fw_);
    }
    ~ElfFirmware() {
        for (uint8_t* p : {fw_.flash, fw_.eeprom, fw_.fuse, fw_.lockbits}) std::free(p);
        if (keep_symbols_) return;
        for (uint32_t i = 0; i < fw_.symbolcount; ++i) std::free(fw_.symbol[i]);
        std::free(fw_.symbol);
    }
    ElfFirmware(const ElfFirmware&) = delete;
    ElfFirmware& operator=(const ElfFirmware&) = delete;

    // elf_read_firmware's result: 0 when it read the file (it may have allocated either way)
    int read(const char* path) { return elf_read_firmware(path, &fw_); }
    elf_firmware_t& get() { return fw_; }

private:
    elf_firmware_t fw_;
    bool keep_symbols_;
};

}  // namespace pssim
