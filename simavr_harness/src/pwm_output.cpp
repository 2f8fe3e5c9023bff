#include "pssim/pwm_output.hpp"

#include <simavr/avr_timer.h>
#include <simavr/sim_avr.h>
#include <simavr/sim_interrupts.h>
#include <simavr/sim_io.h>

#include <cstdio>

#include "../../avr/board/board_map.hpp"

namespace pssim {

namespace {
constexpr uint16_t kPortB = 0x25, kDdrB = 0x24, kTccr1a = 0x80, kTccr1b = 0x81, kOcr1al = 0x88, kOcr1ah = 0x89;
constexpr uint8_t kTimer1OvfVector = 13;  // ATmega88 TIMER1_OVF_vect_num
}  // namespace

struct PwmHooks {
    static void compare(avr_irq_t*, uint32_t v, void* p) {
        auto* self = static_cast<PwmOutput*>(p);
        self->compare_level_ = v & 1;
        self->update_pin(self->sim_.cycles());
    }
    static void reg(avr_irq_t* irq, uint32_t v, void* p) {
        auto* self = static_cast<PwmOutput*>(p);
        (void)irq;
        (void)v;
        // iomem IRQs fire on reads too: take the register contents, compare with what we had.
        const avr_t* avr = self->sim_.avr();
        const uint8_t a = avr->data[kTccr1a], b = avr->data[kTccr1b];
        self->portb_ = avr->data[kPortB];
        self->ddrb_ = avr->data[kDdrB];
        if (a != self->tccr1a_ || b != self->tccr1b_) {
            self->tccr1a_ = a;
            self->tccr1b_ = b;
            self->check_mode();
        }
        self->update_pin(self->sim_.cycles());
    }
    static void ocr(avr_irq_t*, uint32_t, void* p) {
        auto* self = static_cast<PwmOutput*>(p);
        const avr_t* avr = self->sim_.avr();
        const uint16_t v = uint16_t(avr->data[kOcr1al] | (avr->data[kOcr1ah] << 8));
        if (v == self->ocr1a_) return;
        const uint64_t now = self->sim_.cycles();
        const uint8_t mode = self->wgm_;
        const bool fast8to10 = mode >= 5 && mode <= 7;
        // A change of the high byte alone is a defect only if no write follows at once: the workaround's
        // pair (v ^ 1, then v) may change only the high byte in its first write, when v ^ 1 has the old low
        // byte (old 0x0FE, new 0x1FF); its second write changes the low byte (found by pssoak).
        if (self->high_only_at_ && now - self->high_only_at_ > 16) self->report_high_only();
        self->high_only_at_ = fast8to10 && (v & 0xFF) == (self->ocr1a_ & 0xFF) ? now : 0;
        // The overflow ISR writes within a few hundred cycles of TOV; later writes are mid-period.
        static const uint16_t prescalers[8] = {0, 1, 8, 64, 256, 1024, 0, 0};
        const uint16_t top = mode == 5 ? 255 : mode == 6 ? 511 : 1023;
        const uint64_t period = uint64_t(top + 1) * prescalers[self->tccr1b_ & 0x7];
        if (fast8to10 && self->last_tov_ && now - self->last_tov_ > 400 && now - self->last_tov_ < period)
            self->defect("OCR1A written mid-period (outside TIMER1_OVF): simavr 1.6 applies it at once and "
                         "glitches that period; update it in the overflow interrupt");
        self->ocr1a_ = v;
    }
    static void tov(avr_irq_t*, uint32_t v, void* p) {
        if (v) static_cast<PwmOutput*>(p)->last_tov_ = static_cast<PwmOutput*>(p)->sim_.cycles();
    }
};

PwmOutput::PwmOutput(Simulator& sim, bool strict) : sim_(sim), strict_(strict) {
    avr_t* avr = sim.avr();
    avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_TIMER_GETIRQ('1'), TIMER_IRQ_OUT_COMP + AVR_TIMER_COMPA),
                            PwmHooks::compare, this);
    for (uint16_t r : {kPortB, kDdrB, kTccr1a, kTccr1b})
        avr_irq_register_notify(avr_iomem_getirq(avr, r, nullptr, AVR_IOMEM_IRQ_ALL), PwmHooks::reg, this);
    avr_irq_register_notify(avr_iomem_getirq(avr, kOcr1al, nullptr, AVR_IOMEM_IRQ_ALL), PwmHooks::ocr, this);
    avr_irq_register_notify(avr_get_interrupt_irq(avr, kTimer1OvfVector) + AVR_INT_IRQ_PENDING, PwmHooks::tov, this);
    // A reset clears OCR1A and stops the timer: the checks above compare with what the chip now holds (a
    // stale OCR1A from before a power cycle made the first write after it look like a high-byte-only change:
    // found by pssoak)
    sim.on_reset([this] {
        ocr1a_ = 0;
        last_tov_ = 0;
        high_only_at_ = 0;
    });
}

void PwmOutput::report_high_only() {
    defect("OCR1A: a change of the high byte only is ignored by simavr 1.6 in fast PWM modes 5-7 "
           "(write OCR1A twice, e.g. OCR1A = v ^ 1; OCR1A = v;)");
}

void PwmOutput::defect(const std::string& what) {
    sim_.warn(what);
    if (strict_ && strict_failure_.empty()) {
        strict_failure_ = what;
        sim_.request_stop();
    }
}

void PwmOutput::check_mode() {
    const uint8_t wgm = uint8_t(((tccr1b_ >> 3) & 0x3) << 2 | (tccr1a_ & 0x3));
    const bool running = (tccr1b_ & 0x7) != 0;
    wgm_ = wgm;
    if (!running || wgm == 0) return;
    if (wgm == 5 || wgm == 6 || wgm == 7 || wgm == 15) return;
    char buf[160];
    const bool unsupported = wgm == 1 || wgm == 2 || wgm == 3 || wgm == 10;
    std::snprintf(buf, sizeof buf, "Timer1 mode %u is %s by simavr 1.6 (use fast PWM mode 5, 6, 7 or 15)", wgm,
                  unsupported ? "not emulated" : "emulated wrongly");
    defect(buf);
}

void PwmOutput::update_pin(uint64_t cycle) {
    const bool driven = ddrb_ & (1u << board::kPwmPortBBit);
    const bool connected = (tccr1a_ >> 6) & 0x3;  // COM1A1:0
    const bool level = driven && (connected ? compare_level_ : ((portb_ >> board::kPwmPortBBit) & 1));
    if (level == level_) return;
    level_ = level;
    ++edges_;
    if (level) {
        if (last_rise_) high_in_last_period_ = last_fall_ > last_rise_ ? last_fall_ - last_rise_ : 0;
        prev_rise_ = last_rise_;
        last_rise_ = cycle;
    } else {
        last_fall_ = cycle;
    }
    for (auto& fn : listeners_) fn(cycle, level);
}

double PwmOutput::mean_voltage(uint64_t now) const {
    const double v = board::kAdcRefMillivolts / 1000.0;
    if (prev_rise_ == 0 || last_rise_ <= prev_rise_) return level_ ? v : 0.0;
    const uint64_t period = last_rise_ - prev_rise_;
    const uint64_t since = now - std::max(last_rise_, last_fall_);
    if (since > 2 * period) return level_ ? v : 0.0;  // stopped toggling
    return v * double(high_in_last_period_) / double(period);
}

}  // namespace pssim
