// Shared by the AVR bench image (avr/bench/controller_bench.cpp) and its host runner
// (tests/bench/bench_controllers.cpp): the parameter sets, the input sequence and the debug-port tags.
//
// Debug port: the image writes a 16-bit value to GPIOR2:GPIOR1, then a tag to GPIOR0. The runner hooks
// GPIOR0 writes, so it sees each value and the exact cycle of each tag.
#pragma once
#include <stdint.h>

#include "pscontrol/params.hpp"

namespace bench {

enum Law : uint8_t { ps = 0, euler_pi, euler_pid, bilinear_pi, bilinear_pid, law_count };

struct Case {
    uint8_t law;
    pscontrol::ControllerParams params;
};

// Per law: the paper's defaults, a fast loop with a large gain, and a slow one.
constexpr Case kCases[] = {
    {ps, {1000, 500, 0, 110}},          {ps, {12000, 2000, 0, 1}},          {ps, {300, 100000, 0, 10000}},
    {euler_pi, {1000, 500, 0, 110}},    {euler_pi, {6000, 2000, 0, 1}},     {euler_pi, {300, 100000, 0, 10000}},
    {euler_pid, {1000, 500, 20, 110}},  {euler_pid, {2000, 2000, 3, 1}},    {euler_pid, {300, 100000, 9000, 10000}},
    {bilinear_pi, {1000, 500, 0, 110}}, {bilinear_pi, {12000, 2000, 0, 1}}, {bilinear_pi, {300, 100000, 0, 10000}},
    {bilinear_pid, {1000, 500, 20, 110}}, {bilinear_pid, {2000, 2000, 3, 1}},
    {bilinear_pid, {300, 100000, 2000, 10000}},
};
constexpr uint8_t kCaseCount = sizeof(kCases) / sizeof(kCases[0]);
constexpr uint16_t kStepsPerCase = 300;

// Inputs: a 16-bit Galois LFSR; every 4th step a full-scale swing to reach the saturation paths.
inline uint16_t lfsr_next(uint16_t s) { return uint16_t((s >> 1) ^ (-(s & 1u) & 0xB400u)); }
inline int16_t input_from(uint16_t r, uint16_t step) {
    if ((step & 3) == 3) return (r & 1) ? 1024 : 0;
    return int16_t(r % 1025u);
}

enum Tag : uint8_t {
    tag_update_start = 0x01,
    tag_update_end = 0x02,
    tag_w = 0x10,
    tag_y = 0x11,
    tag_u = 0x12,
    tag_case = 0x20,        // value = case index
    tag_configure_start = 0x30,
    tag_configure_end = 0x31,  // value = Status
    tag_calibrate_start = 0x40,
    tag_calibrate_end = 0x41,
    tag_done = 0xFF,
};

// Data-space addresses of the ATmega88's general-purpose I/O registers.
constexpr uint16_t kGpior0 = 0x3E, kGpior1 = 0x4A, kGpior2 = 0x4B;

}  // namespace bench
