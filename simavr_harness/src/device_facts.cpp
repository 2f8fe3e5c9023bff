#include "pssim/device_facts.hpp"

#include <simavr/avr_flash.h>
#include <simavr/sim_avr.h>

#include <cstring>
#include <stdexcept>

namespace pssim {

namespace {
uint8_t mask(const avr_regbit_t& b) { return uint8_t(b.mask << b.bit); }

// The self-programming module of the core ("flash"): SPMCSR's address, its bits and the page size.
const avr_flash_t* flash_module(const avr_t* avr) {
    for (const avr_io_t* io = avr->io_port; io; io = io->next)
        if (io->kind && std::strcmp(io->kind, "flash") == 0) return reinterpret_cast<const avr_flash_t*>(io);
    return nullptr;
}
}  // namespace

DeviceFacts device_facts(const avr_t* avr) {
    DeviceFacts f;
    f.mcu = avr->mmcu ? avr->mmcu : "";
    f.sram_start = uint16_t(avr->ioend + 1);  // simavr's ioend is RAMSTART - 1
    f.ramend = avr->ramend;
    f.flash_bytes = avr->flashend + 1;
    f.eeprom_bytes = avr->e2end + 1;
    f.mcusr = avr->reset_flags.porf.reg;
    f.porf = mask(avr->reset_flags.porf);
    f.extrf = mask(avr->reset_flags.extrf);
    f.spl = R_SPL;  // the core's stack pointer (sim_avr.h): the same data address on every AVR core
    f.sph = R_SPH;
    const avr_flash_t* fl = flash_module(avr);
    if (!fl || !f.mcusr || !f.porf || f.ramend <= f.sram_start)
        throw std::runtime_error("libsimavr's " + f.mcu + " core lacks the facts the harness needs");
    f.spmcsr = fl->r_spm;
    f.spm_page_bytes = fl->spm_pagesize;
    f.spmen = mask(fl->selfprgen);
    f.pgers = mask(fl->pgers);
    f.pgwrt = mask(fl->pgwrt);
    f.blbset = mask(fl->blbset);
    f.rwwsre = mask(fl->rwwsre);
    return f;
}

}  // namespace pssim
