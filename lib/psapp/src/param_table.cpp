#include "psapp/param_table.hpp"

#include <stddef.h>

#include "pscontrol/flash_data.hpp"

namespace pscontrol {
namespace {

// The firmware's shortest T_v: the laws run at 1 ms (kTsMsMin), but a `set` of a law parameter redesigns
// the law in the main loop, which takes milliseconds on the 8 MHz AVR: commands back to back cost samples
// at T_v = 1, 2 and 3 ms, none at 5 ms (measured: tests/firmware/test_shell.cpp,
// CommandsCostNoSamplesAtTheShortestTv).
constexpr uint16_t kTvMsMinFirmware = 5;
static_assert(kTvMsMinFirmware >= kTsMsMin, "within the laws' range");

// The names in ParamId order, then the enumerations' choices: one "\0"-separated string, searched by
// find_word and printed from where it is (20-byte fixed-width entries cost 3x the flash).
const char kWords[] PSC_FLASH =
    "algo\0mode\0kr\0ti\0td\0tv\0eps\0w\0m\0wsrc\0"                            // 0..9
    "ps\0euler-pi\0euler-pid\0bilinear-pi\0bilinear-pid\0manual\0auto\0uart\0pot\0"  // 10..18
    "?";  // 19: an enumeration's value that is no choice
constexpr uint8_t kAlgoChoices = 10, kModeChoices = 15, kWsrcChoices = 17, kNoChoice = 19;

// One entry: 8 bytes, read a field at a time.
struct Row {
    uint8_t choices;  // an enumeration's first choice in kWords (its min is 0); 0: decimal
    uint8_t min;
    uint16_t def;
    int32_t max;
};
// The defaults are Chamraz & Balogh's PS (section 4.1).
const Row kRows[kParamCount] PSC_FLASH = {
    {kAlgoChoices, 0, 0, 4},                       // algo: ps
    {kModeChoices, 0, 1, 1},                       // mode: auto
    {0, 0, 1000, kKpMilliMax},                     // kr: K_R = 1
    {0, 0, 500, int32_t(kTiMsMax)},                // ti: T_I = 0.5 s (0 = no integral action)
    {0, 0, 0, int32_t(kTdMsMax)},                  // td: T_D
    {0, kTvMsMinFirmware, 110, kTsMsMax},          // tv: T_v = 0.11 s
    {0, 0, 1000, 1000},                            // eps = 1
    {0, 0, 0, 5000},                               // w: setpoint, V
    {0, 0, 0, 5000},                               // m: manual output, V
    {kWsrcChoices, 0, 0, 1},                       // wsrc: setpoint from the command line
};

// id < kParamCount (param_table.hpp); not inlined: the address arithmetic once, not in every accessor
__attribute__((noinline, pure)) const Row& row(ParamId id) { return kRows[uint8_t(id)]; }
// An enumeration's max, its last choice: 8 bits (on the AVR the low byte alone is read: little-endian)
uint8_t last_choice(ParamId id) {
#if defined(__AVR__)
    return psc_flash_byte(&row(id).max);
#else
    return uint8_t(psc_flash_dword(&row(id).max));
#endif
}

// v * 10 + d, saturating above every maximum (no 32-bit overflow, whatever the digits)
uint32_t ten_times_plus(uint32_t v, uint8_t d) {
    if (uint8_t(v >> 24) >= 0x19) return v;  // 0x19000000 * 10 would not fit 32 bits
    return (v << 3) + (v << 1) + d;          // shifts: no 32-bit multiply linked
}

const char kParseText[] PSC_FLASH = "ok\0bad number\0out of range\0unknown choice";

}  // namespace

// bitwise long division (libgcc's 32-bit division would cost 108 B and ~650 cycles a digit)
uint8_t div10(uint32_t& u) {
    uint8_t r = 0;
    for (uint8_t i = 32; i; --i) {
        r = uint8_t(r << 1);
        if (int32_t(u) < 0) r |= 1;  // the top bit moves over (a test of one bit, not a 31-bit shift)
        u <<= 1;
        if (r >= 10) {
            r = uint8_t(r - 10);
            u |= 1;
        }
    }
    return r;
}

__attribute__((noinline)) const char* word_at(const char* list, uint8_t i) {  // (LTO would copy the asm)
#if defined(__AVR__)
    // In assembler: LPM Z+ walks the list (the compiler's copies the pointer at each byte: 4 B more).
    // i < 128 (dec/brpl).
    asm("rjmp 2f\n"
        "1: lpm __tmp_reg__, Z+\n\t"
        "tst __tmp_reg__\n\t"
        "brne 1b\n"
        "2: dec %[i]\n\t"
        "brpl 1b"
        : [p] "+z"(list), [i] "+r"(i)
        : "m"(*(const char(*)[256])list));
#else
    for (; i; --i)
        while (psc_flash_byte(list++)) {
        }
#endif
    return list;
}

uint8_t find_word(const char* word, const char* list, uint8_t n) {
    uint8_t i = 0;
#if defined(__AVR__)
    // The loop below in assembler: LPM Z+ and LD X+ (the compiler's copies the pointers at each byte)
    const char* w;
    char c, t;
    asm("1: cp %[i], %[n]\n\t"
        "breq 9f\n\t"
        "movw %A[w], %A[word]\n"
        "2: lpm %[c], Z+\n\t"
        "ld %[t], %a[w]+\n\t"
        "cp %[c], %[t]\n\t"
        "brne 3f\n\t"
        "tst %[c]\n\t"
        "brne 2b\n\t"
        "rjmp 9f\n"  // both ended: found
        "3: tst %[c]\n\t"
        "breq 5f\n"  // this word ended first: the next one starts here
        "4: lpm %[c], Z+\n\t"  // the rest of this word
        "tst %[c]\n\t"
        "brne 4b\n"
        "5: inc %[i]\n\t"
        "rjmp 1b\n"
        "9:"
        : [i] "+r"(i), [p] "+z"(list), [w] "=&x"(w), [c] "=&r"(c), [t] "=&r"(t)
        : [word] "r"(word), [n] "r"(n)
        : "memory");  // (memory operands would keep `word` in a saved pair)
#else
    for (; i < n; ++i) {
        const char* w = word;
        char c;
        while ((c = char(psc_flash_byte(list++))) == *w && c) ++w;
        if (c == *w) break;  // both ended
        while (c) c = char(psc_flash_byte(list++));  // the rest of this word
    }
#endif
    return i;
}

const char* param_word(uint8_t i) { return word_at(kWords, i); }
const char* param_name(ParamId id) { return param_word(uint8_t(id)); }
uint8_t first_choice(ParamId id) { return psc_flash_byte(&row(id).choices); }
bool param_is_enum(ParamId id) { return first_choice(id) != 0; }
int32_t param_min(ParamId id) { return psc_flash_byte(&row(id).min); }
int32_t param_max(ParamId id) { return int32_t(psc_flash_dword(&row(id).max)); }
int32_t param_def(ParamId id) { return psc_flash_word(&row(id).def); }
// One out-of-line copy for the record check, the boot scan and `set` (bytes).
__attribute__((noinline)) bool param_in_range(ParamId id, int32_t v) {
#if defined(__AVR__)
    // In assembler: min <= v as a 32-bit compare with the byte min, then max >= v with each byte of max
    // read just before its compare (LPM leaves the flags alone). 44 B; the compiler's takes 72 B.
    static_assert(offsetof(Row, min) == 1 && offsetof(Row, max) == 4 && sizeof(Row) == 8, "the offsets below");
    bool ok = false;
    const uint8_t* r = &kRows[0].min;
    uint8_t t;
    asm("add  %A[p], %[off]\n\t"  // the row's min
        "adc  %B[p], __zero_reg__\n\t"
        "lpm  %[t], Z\n\t"
        "cp   %A[v], %[t]\n\t"
        "cpc  %B[v], __zero_reg__\n\t"
        "cpc  %C[v], __zero_reg__\n\t"
        "cpc  %D[v], __zero_reg__\n\t"
        "brlt 1f\n\t"
        "adiw %[p], 3\n\t"  // max
        "lpm  %[t], Z+\n\t"
        "cp   %[t], %A[v]\n\t"
        "lpm  %[t], Z+\n\t"
        "cpc  %[t], %B[v]\n\t"
        "lpm  %[t], Z+\n\t"
        "cpc  %[t], %C[v]\n\t"
        "lpm  %[t], Z\n\t"
        "cpc  %[t], %D[v]\n\t"
        "brlt 1f\n\t"
        "inc  %[ok]\n"
        "1:"
        : [ok] "+r"(ok), [p] "+z"(r), [t] "=&r"(t)
        : [off] "r"(uint8_t(uint8_t(id) * sizeof(Row))), [v] "r"(v));
    return ok;
#else
    return v >= param_min(id) && v <= param_max(id);
#endif
}

bool find_param(const char* name, ParamId& id) {
    const uint8_t i = find_word(name, kWords, kParamCount);
    id = ParamId(i);
    return i < kParamCount;
}

const char* parse_result_text(ParseResult r) { return word_at(kParseText, uint8_t(r)); }

uint32_t parse_decimal(const char* text, uint8_t decimals) {
    uint32_t v = 0;
    // -1 - (integer digits) before the point, then the fraction digits: one register for both
    int8_t place = -1;
    for (;;) {
        uint8_t d = 0;
        if (const char ch = *text) {
            ++text;
            if (ch == '.' && place < -1) {
                place = 0;
                continue;
            }
            d = uint8_t(ch - '0');
            if (d > 9) return v | kNotANumber;
            if (place < 0) {
                if (uint8_t(decimals - --place) > 11) return v | kNotANumber;  // > 10 - decimals integers
            } else if (++place > int8_t(decimals)) {
                return v | kNotANumber;
            }
        } else {  // the end: the missing fraction digits as zeros, through the same multiply
            if (place == -1 || place == 0) return v | kNotANumber;  // "", "1."
            if (place < 0) place = 0;
            if (place++ >= int8_t(decimals)) break;
        }
        v = ten_times_plus(v, d);
    }
    return v;
}

ParseResult parse_param(ParamId id, const char* text, int32_t& raw) {
    if (const uint8_t c = first_choice(id)) {
        const uint8_t max = last_choice(id);
        const uint8_t i = find_word(text, word_at(kWords, c), uint8_t(max + 1));
        if (i > max) return ParseResult::unknown_choice;
        raw = i;
        return ParseResult::ok;
    }
    const uint32_t v = parse_decimal(text, kDecimals);
    if (not_a_number(v)) return ParseResult::bad_number;
    // (every min is >= 0: a saturated v, negative as int32_t, is out of range too)
    if (!param_in_range(id, int32_t(v))) return ParseResult::out_of_range;
    raw = int32_t(v);
    return ParseResult::ok;
}

const char* choice_word(ParamId id, int32_t raw) {
    const uint8_t c = first_choice(id);
    if (!c) return nullptr;
    return word_at(kWords, uint32_t(raw) <= uint32_t(param_max(id)) ? uint8_t(c + raw) : kNoChoice);
}

uint8_t format_param(ParamId id, int32_t raw, char* buf) {
    if (const char* w = choice_word(id, raw)) {
        uint8_t n = 0;
        while ((buf[n] = char(psc_flash_byte(w + n))) != 0) ++n;
        return n;
    }
    return format_decimal(uint32_t(raw), kDecimals, buf);  // every range starts at 0 or above
}

// The digits of u, the highest first, `point` of them before the last: a recursion a digit (<= 10 deep)
// needs no buffer to turn them round.
static char* put_digits(char* out, uint32_t u, int8_t point) {
    const char d = char('0' + div10(u));
    if (u || point > 0) out = put_digits(out, u, int8_t(point - 1));  // no leading zeros, but "0.037"
    if (point == 1) *out++ = '.';
    *out++ = d;
    return out;
}

uint8_t format_decimal(uint32_t u, uint8_t decimals, char* buf) {
    char* end = put_digits(buf, u, int8_t(decimals));
    *end = 0;
    return uint8_t(end - buf);
}

void default_params(ParamSet& s) {
#if defined(__AVR__)
    // In assembler: each row's 16-bit def, zero-extended, by LPM Z+ and ST X+ (the compiler's: 46 B)
    static_assert(offsetof(Row, def) == 2 && sizeof(Row) == 8 && sizeof s.v == 4 * kParamCount, "the offsets below");
    const uint16_t* r = &kRows[0].def;
    int32_t* v = s.v;
    uint8_t n = kParamCount, t;
    asm volatile(
        "1: lpm %[t], Z+\n\t"
        "st %a[v]+, %[t]\n\t"
        "lpm %[t], Z\n\t"
        "st %a[v]+, %[t]\n\t"
        "st %a[v]+, __zero_reg__\n\t"
        "st %a[v]+, __zero_reg__\n\t"
        "adiw %[r], 7\n\t"  // the next row's def
        "dec %[n]\n\t"
        "brne 1b"
        : [r] "+z"(r), [v] "+x"(v), [n] "+r"(n), [t] "=&r"(t)
        :
        : "memory");
#else
    const Row* r = kRows;  // the rows walked in order: no row() call and index arithmetic a parameter
    for (int32_t& v : s.v) v = psc_flash_word(&(r++)->def);
#endif
}

bool params_in_range(const ParamSet& s) {
    for (uint8_t i = 0; i < kParamCount; ++i)
        if (!param_in_range(ParamId(i), s.v[i])) return false;
    return true;
}

Algorithm param_algorithm(const ParamSet& p) { return Algorithm(uint8_t(p.get(ParamId::algo))); }

ControllerParams controller_params(const ParamSet& p) {
    return {uint16_t(p.get(ParamId::kr)), uint32_t(p.get(ParamId::ti)), uint32_t(p.get(ParamId::td)),
            uint16_t(p.get(ParamId::tv))};
}

#if !defined(__AVR__)
const char* param_unit(ParamId id) {
    static const char* const units[kParamCount] = {"", "", "", "s", "s", "s", "", "V", "V", ""};
    return units[uint8_t(id)];
}
const char* param_description(ParamId id) {
    static const char* const text[kParamCount] = {
        "control law: ps, euler-pi, euler-pid, bilinear-pi, bilinear-pid",
        "manual or auto",
        "gain K_R (K_P)",
        "integral time T_I, 0 = no integral action",
        "derivative time T_D (PID laws)",
        "sampling period T_v",
        "output applied eps * T_v after the sample (0 = at once)",
        "setpoint",
        "manual output",
        "setpoint source: uart (the w parameter) or pot (ADC4)"};
    return text[uint8_t(id)];
}
#endif

}  // namespace pscontrol
