#include "fuse_reads.hpp"

#include <simavr/sim_cycle_timers.h>

namespace pssim {

namespace {
constexpr uint16_t kZl = 30, kZh = 31;
}  // namespace

Simulator::FuseReads::FuseReads(Simulator& sim) : sim_(sim) {
    avr_t* avr = sim.avr_;
    auto& w = avr->io[AVR_DATA_TO_IO(sim.device().spmcsr)].w;
    chained_ = w.c;
    chained_param_ = w.param;
    // avr_register_io_write refuses (aborts) a second handler; wrapping the first keeps simavr's.
    w.c = on_spmcsr_write;
    w.param = this;
}

void Simulator::FuseReads::on_spmcsr_write(avr_t* avr, avr_io_addr_t addr, uint8_t v, void* param) {
    auto* self = static_cast<FuseReads*>(param);
    if (self->chained_) self->chained_(avr, addr, v, self->chained_param_);
    else avr->data[addr] = v;
    const DeviceFacts& d = self->sim_.device();
    if ((v & (d.spmen | d.pgers | d.pgwrt | d.blbset | d.rwwsre)) != (d.spmen | d.blbset)) return;
    // Inside the write avr->pc and avr->cycle are still those of the writing instruction: OUT takes one
    // cycle, STS (avr-libc's boot_lock_fuse_bits_get) and ST two. The LPM may start up to three cycles
    // after it ends (the datasheet's "within three CPU cycles", read generously).
    const uint16_t op = uint16_t(avr->flash[avr->pc] | (avr->flash[avr->pc + 1] << 8));
    const uint64_t length = (op & 0xF800) == 0xB800 ? 1 : 2;
    self->open_ = true;
    self->last_start_ = avr->cycle + length + 3;
    avr_cycle_timer_register(avr, 1, keep_stepping, self);
}

// Fires after each instruction while the window is open: a timer one cycle ahead bounds simavr's
// run_cycle_count, so every avr_run executes one instruction and the run loop sees the LPM coming.
avr_cycle_count_t Simulator::FuseReads::keep_stepping(avr_t* avr, avr_cycle_count_t when, void* param) {
    auto* self = static_cast<FuseReads*>(param);
    if (self->open_ && avr->cycle > self->last_start_) self->open_ = false;  // no LPM came: BLBSET expired
    return self->open_ ? when + 1 : 0;
}

bool Simulator::FuseReads::before_step() {
    avr_t* avr = sim_.avr_;
    if (!open_) return false;
    if (avr->cycle > last_start_) {
        open_ = false;
        return false;
    }
    if (avr->state != cpu_Running || avr->pc + 1 >= uint32_t(avr->flashend) + 1) return false;
    const uint16_t op = uint16_t(avr->flash[avr->pc] | (avr->flash[avr->pc + 1] << 8));
    if (op == 0x95C8) dest_ = 0;  // LPM (r0)
    else if ((op & 0xFE0E) == 0x9004) dest_ = uint8_t((op >> 4) & 0x1F);  // LPM Rd, Z and LPM Rd, Z+
    else return false;
    z_ = uint16_t(avr->data[kZl] | (avr->data[kZh] << 8));
    return true;
}

void Simulator::FuseReads::after_step() {
    open_ = false;  // the hardware clears BLBSET and SPMEN once the read completes
    const int v = fuse_byte_for_z(sim_.fuses_, z_);
    if (v >= 0) sim_.avr_->data[dest_] = uint8_t(v);  // other Z: left as simavr read it (flash)
}

}  // namespace pssim
