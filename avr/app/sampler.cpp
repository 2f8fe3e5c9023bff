#include "sampler.hpp"

#include <util/atomic.h>

#include "../board/board_map.hpp"
#include "../drivers/adc.hpp"
#include "../drivers/pwm.hpp"
#include "../drivers/tick.hpp"

namespace {
// written by main (atomically), read by the tick
volatile uint16_t g_tv_ms = 110;
volatile bool g_read_pot;
volatile uint16_t g_apply_counts, g_apply_in;  // g_apply_in: ticks until the pending output; 0 = none
// written by the interrupts
volatile uint16_t g_ms, g_sample_ms;  // ms ticks, wrapping: T_v and eps * T_v are <= 10 s
volatile uint16_t g_y, g_pot, g_overruns;
volatile bool g_ready;
uint16_t s_until_sample = 1;  // tick only
uint32_t s_taken;              // main only: the sample index (overruns are counted apart)
}  // namespace

void on_tick() {
    const uint16_t now = uint16_t(g_ms + 1);
    g_ms = now;
    if (g_apply_in && --g_apply_in == 0) pwm_set_from_isr(g_apply_counts);
    if (--s_until_sample == 0) {
        s_until_sample = g_tv_ms;
        g_sample_ms = now;
        adc_start(board::kPlantAdcChannel);
    }
}

void on_adc(uint8_t channel, uint16_t code) {
    if (channel == board::kPlantAdcChannel) {
        g_y = code;
        if (g_read_pot) {
            adc_start(board::kSetpointAdcChannel);
            return;
        }
    } else {
        g_pot = code;
    }
    if (g_ready) ++g_overruns;
    g_ready = true;
}

void sampler_configure(uint16_t tv_ms, bool read_pot) {
    ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
        g_tv_ms = tv_ms ? tv_ms : 1;
        g_read_pot = read_pot;
        if (s_until_sample > g_tv_ms) s_until_sample = g_tv_ms;
    }
}

// The main loop's calls run with interrupts on (ATOMIC_FORCEON: no SREG to save); sampler_configure
// also runs before they are first enabled.
bool sampler_take(Reading& r) {
    bool got = false;
    ATOMIC_BLOCK(ATOMIC_FORCEON) {  // interrupts off for a few cycles only when there is nothing new
        if (g_ready) {
            got = true;
            r.at_ms = g_sample_ms;
            r.y = g_y;
            r.pot = g_pot;
            g_ready = false;
        }
    }
    if (got) r.n = ++s_taken;
    return got;
}

void sampler_apply(uint16_t counts, uint16_t at_ms, uint16_t delay_ms) {
    ATOMIC_BLOCK(ATOMIC_FORCEON) {
        const uint16_t elapsed = uint16_t(g_ms - at_ms);
        if (delay_ms <= elapsed) {
            g_apply_in = 0;
            pwm_set_from_isr(counts);  // interrupts are off in this block
        } else {
            g_apply_counts = counts;
            g_apply_in = uint16_t(delay_ms - elapsed);
        }
    }
}

uint16_t sampler_overruns() {
    uint16_t v;
    ATOMIC_BLOCK(ATOMIC_FORCEON) { v = g_overruns; }
    return v;
}
