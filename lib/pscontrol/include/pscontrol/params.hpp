// Physical controller parameters in integer units, their documented ranges, and the status codes every
// conversion and configure() returns. These ranges are the single source of truth for the firmware shell,
// the EEPROM record and psctl's parameter files.
#pragma once
#include <stdint.h>

namespace pscontrol {

// K_R (Chamraz) or K_P (Bengtsson) in thousandths; times in milliseconds.
struct ControllerParams {
    uint16_t kp_milli;  // gain x 1000, kKpMilliMax at most
    uint32_t ti_ms;     // integral time T_I; 0 switches integral action off
    uint32_t td_ms;     // derivative time T_D (PID laws only)
    uint16_t ts_ms;     // sampling period T_v = T_s
};

constexpr uint16_t kKpMilliMax = 30000;      // 30.000
constexpr uint32_t kTiMsMax = 1000000;       // 1000 s
constexpr uint32_t kTdMsMax = 100000;        // 100 s
constexpr uint16_t kTsMsMin = 1;             // 1 ms
constexpr uint16_t kTsMsMax = 10000;         // 10 s

// The paper's PS defaults (Chamraz & Balogh section 4.1): K_R = 1, T_I = 0.5 s, T_v = 0.11 s.
constexpr ControllerParams kChamrazDefaults = {1000, 500, 0, 110};

enum class Status : uint8_t {
    ok = 0,
    kp_out_of_range,
    ti_out_of_range,
    td_out_of_range,
    ts_out_of_range,
    limits_invalid,
    gain_too_high,       // the worst-case sum would leave int32: refused instead of overflowing
    unstable_recursion,  // a recursive law whose homogeneous solution grows (pole outside / repeated on |z|=1)
    coefficients_invalid,  // a coefficient the algorithm does not have is non-zero
};

// Short lower-case reason, suitable for the firmware's "err <reason>" replies. On the AVR the text is
// in flash (read it with pgm_read_byte / the shell's line_P), on the host an ordinary string.
const char* status_text(Status s);

// Checks only the documented ranges (not the fixed-point headroom, which depends on the law).
Status check_ranges(const ControllerParams& p);

}  // namespace pscontrol
