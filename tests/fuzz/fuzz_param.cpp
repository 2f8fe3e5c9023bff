// The parameter text of lib/psapp (the firmware's `set`/`get` and psctl's files use it): parse_param,
// parse_decimal, format_param and format_decimal on arbitrary text and numbers.
// Checks beyond "no crash": every result agrees with an independent reference written from the
// header's specification (digits [ '.' digits ], at most 10 - decimals integer digits and `decimals`
// fraction digits); an accepted value is in its range and formats back to text that parses to it again;
// format_decimal agrees with printf and stays in its 12 bytes.
#include <cstdint>
#include <cstring>
#include <string>

#include "fuzz_check.hpp"
#include "psapp/param_table.hpp"

using namespace pscontrol;

namespace {

// The reference: the number in units of 10^-decimals, -1 for text that is no number.
int64_t reference_decimal(const std::string& t, unsigned decimals) {
    size_t i = 0, ints = 0, fracs = 0;
    uint64_t v = 0;
    while (i < t.size() && t[i] >= '0' && t[i] <= '9') v = v * 10 + unsigned(t[i++] - '0'), ++ints;
    if (ints == 0 || ints > 10 - decimals) return -1;
    if (i < t.size() && t[i] == '.') {
        ++i;
        while (i < t.size() && t[i] >= '0' && t[i] <= '9') v = v * 10 + unsigned(t[i++] - '0'), ++fracs;
        if (fracs == 0 || fracs > decimals) return -1;
    }
    if (i != t.size()) return -1;
    for (; fracs < decimals; ++fracs) v *= 10;
    return int64_t(v);
}

// parse_decimal's saturation: a value from 0x19000000 * 10 on is held at 0x19000000 or above
constexpr uint64_t kSaturatesFrom = uint64_t(0x19000000) * 10;

void check_parse_decimal(const std::string& t, uint8_t decimals) {
    const uint32_t got = parse_decimal(t.c_str(), decimals);
    const int64_t want = reference_decimal(t, decimals);
    if (want < 0) {
        FUZZ_CHECK(not_a_number(got), "'%s' (%u decimals) is no number, parsed as %u", t.c_str(), decimals, got);
    } else if (uint64_t(want) < kSaturatesFrom) {
        FUZZ_CHECK(got == uint64_t(want), "'%s' (%u decimals): %u, the reference %lld", t.c_str(), decimals, got,
                   (long long)want);
    } else {
        FUZZ_CHECK(!not_a_number(got) && got >= 0x19000000u, "'%s' (%u decimals) did not saturate: %u", t.c_str(),
                   decimals, got);
    }
}

void check_format_decimal(uint32_t u, uint8_t decimals) {
    char buf[12];  // the size the header promises is enough (ASan sees a write past it)
    std::memset(buf, 'x', sizeof buf);
    const uint8_t n = format_decimal(u, decimals, buf);
    uint32_t scale = 1;
    for (uint8_t i = 0; i < decimals; ++i) scale *= 10;
    char want[32];
    if (decimals) std::snprintf(want, sizeof want, "%u.%0*u", u / scale, int(decimals), u % scale);
    else std::snprintf(want, sizeof want, "%u", u);
    FUZZ_CHECK(n == std::strlen(want) && std::strcmp(buf, want) == 0, "format_decimal(%u, %u) = '%.12s', printf '%s'",
               u, decimals, buf, want);
    check_parse_decimal(buf, decimals);
}

// The table's words for an enumeration, from the host-side names (param_word reads the same list).
int reference_choice(ParamId id, const std::string& t) {
    const uint8_t first = first_choice(id);
    for (int32_t v = 0; v <= param_max(id); ++v)
        if (t == param_word(uint8_t(first + v))) return v;
    return -1;
}

void check_param(ParamId id, const std::string& t) {
    int32_t raw = -12345;
    const ParseResult r = parse_param(id, t.c_str(), raw);
    if (param_is_enum(id)) {
        const int want = reference_choice(id, t);
        FUZZ_CHECK(want < 0 ? r == ParseResult::unknown_choice : (r == ParseResult::ok && raw == want),
                   "%s '%s': result %u raw %d, the reference %d", param_name(id), t.c_str(), unsigned(r), raw, want);
    } else {
        const int64_t want = reference_decimal(t, kDecimals);
        const ParseResult expect = want < 0                                        ? ParseResult::bad_number
                                   : want < param_min(id) || want > param_max(id) ? ParseResult::out_of_range
                                                                                   : ParseResult::ok;
        FUZZ_CHECK(r == expect && (r != ParseResult::ok || raw == want), "%s '%s': result %u raw %d, the reference %lld",
                   param_name(id), t.c_str(), unsigned(r), raw, (long long)want);
    }
    if (r != ParseResult::ok) {
        FUZZ_CHECK(raw == -12345, "%s '%s': raw written on error", param_name(id), t.c_str());
        return;
    }
    FUZZ_CHECK(param_in_range(id, raw), "%s '%s' accepted out of range: %d", param_name(id), t.c_str(), raw);
    char buf[16];
    format_param(id, raw, buf);
    int32_t again = -1;
    FUZZ_CHECK(parse_param(id, buf, again) == ParseResult::ok && again == raw, "%s %d -> '%s' -> %d", param_name(id),
               raw, buf, again);
}

void check_format_param(ParamId id, int32_t raw) {
    char buf[16];
    std::memset(buf, 'x', sizeof buf);
    const uint8_t n = format_param(id, raw, buf);
    FUZZ_CHECK(n < sizeof buf && std::strlen(buf) == n, "%s %d: length %u", param_name(id), raw, n);
    if (!param_in_range(id, raw)) {
        if (param_is_enum(id)) FUZZ_CHECK(std::strcmp(buf, "?") == 0, "%s %d -> '%s', not '?'", param_name(id), raw, buf);
        return;
    }
    int32_t again = -1;
    FUZZ_CHECK(parse_param(id, buf, again) == ParseResult::ok && again == raw, "%s %d -> '%s' -> %d", param_name(id),
               raw, buf, again);
}

}  // namespace

// Input: a byte choosing the parameter and the decimals, four bytes of a raw value, then the text.
extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size < 5) return 0;
    const ParamId id = ParamId(data[0] % kParamCount);
    const uint8_t decimals = uint8_t((data[0] >> 4) & 3);
    uint32_t u;
    std::memcpy(&u, data + 1, 4);
    const std::string text(reinterpret_cast<const char*>(data + 5), size - 5);
    const std::string t = text.substr(0, text.find('\0'));  // the C string the firmware would see

    ParamId found;
    if (find_param(t.c_str(), found)) FUZZ_CHECK(t == param_name(found), "'%s' found as %s", t.c_str(), param_name(found));
    check_parse_decimal(t, decimals);
    check_param(id, t);
    check_format_decimal(u, decimals);
    check_format_param(id, int32_t(u));
    // the raw value in range too (most random numbers are not): the round trip of every valid value
    const uint32_t span = uint32_t(param_max(id) - param_min(id)) + 1;
    check_format_param(id, param_min(id) + int32_t(u % span));
    return 0;
}
