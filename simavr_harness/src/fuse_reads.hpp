// Fuse and lock reads from software, which simavr 1.6 does not emulate: after SPMCSR = BLBSET | SPMEN
// an LPM within three cycles reads the fuse or lock byte addressed by Z (0 low, 1 lock, 2 extended,
// 3 high); simavr returns flash[Z]. The Simulator's own part (internal, not a public header):
//  - SPMCSR's write handler (simavr's self-programming module) is wrapped, so only real writes count
//    (the iomem IRQ also fires on reads);
//  - such a write opens a short window and registers a one-cycle timer, which ends the current avr_run
//    chunk right after the writing instruction and keeps every following avr_run to one instruction
//    while the window is open;
//  - the Simulator's run loop asks before each instruction whether it is an LPM inside the window, and
//    afterwards puts the fuse byte into the LPM's destination register.
#pragma once
#include <simavr/sim_avr.h>

#include <cstdint>

#include "pssim/simulator.hpp"

namespace pssim {

struct Simulator::FuseReads {
    explicit FuseReads(Simulator& sim);

    bool window_open() const { return open_; }
    // Before one instruction: true if it is an LPM that reads a fuse byte (call after_step() then).
    bool before_step();
    void after_step();

private:
    static void on_spmcsr_write(avr_t* avr, avr_io_addr_t addr, uint8_t v, void* param);
    static avr_cycle_count_t keep_stepping(avr_t* avr, avr_cycle_count_t when, void* param);

    Simulator& sim_;
    avr_io_write_t chained_ = nullptr;  // simavr's own SPMCSR handler
    void* chained_param_ = nullptr;
    bool open_ = false;
    uint64_t last_start_ = 0;  // the last cycle an LPM may start at and still read a fuse
    uint8_t dest_ = 0;         // the pending LPM's destination register and Z
    uint16_t z_ = 0;
};

}  // namespace pssim
