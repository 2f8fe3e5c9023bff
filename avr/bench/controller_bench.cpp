// Bench image: runs every law over bench::kCases on the ATmega88 and reports inputs, outputs and
// cycle markers through the debug port (see tests/bench/bench_protocol.hpp). Not a product image.
#include <avr/io.h>

#include "bench_protocol.hpp"
#include "pscontrol/controller.hpp"

using namespace pscontrol;

namespace {

inline void barrier() { asm volatile("" ::: "memory"); }

void report(uint8_t tag, uint16_t value) {
    GPIOR1 = uint8_t(value);
    GPIOR2 = uint8_t(value >> 8);
    GPIOR0 = tag;
}

uint16_t g_rng = 0xACE1;

template <class Ctl>
void run_case(const bench::Case& c) {
    Ctl ctl;
    barrier();
    GPIOR0 = bench::tag_configure_start;
    barrier();
    Status s = ctl.configure(c.params);
    barrier();
    report(bench::tag_configure_end, uint16_t(s));
    ctl.set_limits(0, 1024);
    ctl.set_mode(Mode::automatic);
    for (uint16_t i = 0; i < bench::kStepsPerCase; ++i) {
        g_rng = bench::lfsr_next(g_rng);
        const int16_t w = bench::input_from(g_rng, i);
        g_rng = bench::lfsr_next(g_rng);
        const int16_t y = bench::input_from(g_rng, uint16_t(i + 1));
        report(bench::tag_w, uint16_t(w));
        report(bench::tag_y, uint16_t(y));
        int16_t wr = w, yr = y;
        asm volatile("" : "+r"(wr), "+r"(yr));  // inputs ready in registers before the start marker
        barrier();
        GPIOR0 = bench::tag_update_start;
        barrier();
        int16_t u = ctl.update(wr, yr);
        asm volatile("" : "+r"(u));
        barrier();
        GPIOR0 = bench::tag_update_end;
        barrier();
        report(bench::tag_u, uint16_t(u));
    }
}

}  // namespace

int main() {
    // Marker overhead, subtracted by the runner.
    barrier();
    GPIOR0 = bench::tag_calibrate_start;
    barrier();
    GPIOR0 = bench::tag_calibrate_end;
    barrier();
    for (uint8_t i = 0; i < bench::kCaseCount; ++i) {
        const bench::Case c = bench::kCases[i];
        report(bench::tag_case, i);
        switch (c.law) {
            case bench::ps: run_case<PsController>(c); break;
            case bench::euler_pi: run_case<EulerPi>(c); break;
            case bench::euler_pid: run_case<EulerPid>(c); break;
            case bench::bilinear_pi: run_case<BilinearPi>(c); break;
            default: run_case<BilinearPid>(c); break;
        }
    }
    GPIOR0 = bench::tag_done;
    for (;;) {
    }
}
