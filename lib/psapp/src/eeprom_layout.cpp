#include "psapp/eeprom_layout.hpp"

#include <string.h>

namespace pscontrol {

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the record is the ParamSet's little-endian memory image");

// noinline: LTO would copy the assembler into both callers
__attribute__((noinline)) uint16_t crc16_ccitt(const uint8_t* data, uint8_t n, uint16_t crc) {
#if defined(__AVR__)
    // The same loop in assembler, n > 0: the shift's carry is the top bit (36 B, the compiler's is 42 B)
    uint8_t bits, x;
    asm("1: ld %[x], %a[p]+\n\t"
        "eor %B[crc], %[x]\n\t"
        "ldi %[bits], 8\n\t"
        "2: lsl %A[crc]\n\t"
        "rol %B[crc]\n\t"
        "brcc 3f\n\t"
        "eor %A[crc], %A[poly]\n\t"
        "eor %B[crc], %B[poly]\n\t"
        "3: dec %[bits]\n\t"
        "brne 2b\n\t"
        "dec %[n]\n\t"
        "brne 1b"
        : [crc] "+r"(crc), [p] "+e"(data), [n] "+r"(n), [bits] "=&d"(bits), [x] "=&r"(x)
        : [poly] "r"(uint16_t(0x1021)), "m"(*(const uint8_t(*)[256])data));
    return crc;
#else
    while (n--) {
        crc ^= uint16_t(*data++) << 8;
        for (uint8_t i = 8; i; --i) {
            const bool top = crc & 0x8000;
            crc = uint16_t(crc << 1);
            if (top) crc ^= 0x1021;
        }
    }
    return crc;
#endif
}

void encode_record(const ParamSet& p, uint16_t seq, uint8_t out[kRecordSize]) {
    out[0] = kRecordVersion;
    memcpy(out + 1, &seq, 2);
    memcpy(out + kRecordHeader, p.v, sizeof p.v);
    const uint16_t crc = crc16_ccitt(out, kRecordSize - 2);
    out[kRecordSize - 2] = uint8_t(crc >> 8);  // high byte first: the CRC over the record is 0
    out[kRecordSize - 1] = uint8_t(crc);
}

RecordStatus check_record(const uint8_t in[kRecordSize]) {
    uint8_t all = 0xFF;
    for (uint8_t i = 0; i < kRecordSize; ++i) all &= in[i];
    return check_record(in, all == 0xFF);
}

RecordStatus check_record(const uint8_t in[kRecordSize], bool blank) {
    if (blank) return RecordStatus::blank;
    if (in[0] != kRecordVersion) return RecordStatus::bad_version;
    if (crc16_ccitt(in, kRecordSize) != 0) return RecordStatus::bad_crc;
    // the table's ranges, checked on the record's bytes: no second ParamSet on the (AVR's small) stack
    const uint8_t* at = in + kRecordHeader;
    for (uint8_t i = 0; i < kParamCount; ++i, at += 4) {
        int32_t v;
        memcpy(&v, at, 4);
        if (!param_in_range(ParamId(i), v)) return RecordStatus::out_of_range;
    }
    return RecordStatus::ok;
}

RecordStatus decode_record(const uint8_t in[kRecordSize], ParamSet& p, uint16_t& seq) {
    const RecordStatus r = check_record(in);
    if (r == RecordStatus::ok) {
        memcpy(p.v, in + kRecordHeader, sizeof p.v);
        seq = record_seq(in);
    }
    return r;
}

int8_t newest_slot(RecordStatus a, uint16_t seq_a, RecordStatus b, uint16_t seq_b) {
    const bool va = a == RecordStatus::ok, vb = b == RecordStatus::ok;
    if (va && vb) return seq_newer(seq_b, seq_a) ? 1 : 0;
    if (va) return 0;
    if (vb) return 1;
    return -1;
}

namespace {
#if defined(__AVR__)
// The copy loop in assembler: two pointer registers walk both sides (the compiler, short of pointer
// registers where encode_event is inlined, shuffles one pointer through X with MOVWs: 8 B more)
#define PSC_COPY_CHECKED                        \
    "1: ld __tmp_reg__, %a[from]+\n\t"          \
    "st %a[to]+, __tmp_reg__\n\t"               \
    "eor %[x], __tmp_reg__\n\t"                 \
    "dec %[n]\n\t"                              \
    "brne 1b"
#define PSC_COPY_OPERANDS [to] "+e"(to), [from] "+e"(from), [x] "+r"(x), [n] "+r"(n)
#else
// Copies the 7 bytes before an entry's check byte and returns the check they give (one loop for both;
// the AVR's encode_event and decode_event have it in assembler)
uint8_t copy_checked(uint8_t* to, const uint8_t* from) {
    uint8_t x = kEventCheck;
    uint8_t n = kEventEntrySize - 1;
    do x ^= (*to++ = *from++);
    while (--n);
    return x;
}
#endif
}  // namespace

void encode_event(const Event& e, uint8_t out[kEventEntrySize]) {
#if defined(__AVR__)
    uint8_t* to = out;  // the check byte is stored through the pointer the copy leaves behind
    const uint8_t* from = reinterpret_cast<const uint8_t*>(&e);
    uint8_t x = kEventCheck;
    uint8_t n = kEventEntrySize - 1;
    // from in Z and put back (sbiw): the event log keeps its pointer to the event there; Y would be saved
    asm volatile(
        "1: ld __tmp_reg__, Z+\n\t"
        "st %a[to]+, __tmp_reg__\n\t"
        "eor %[x], __tmp_reg__\n\t"
        "dec %[n]\n\t"
        "brne 1b\n\t"
        "st %a[to], %[x]\n\t"
        "sbiw r30, %[n7]"
        : [to] "+x"(to), [x] "+r"(x), [n] "+r"(n)
        : [from] "z"(from), [n7] "n"(kEventEntrySize - 1)
        : "memory");
#else
    out[kEventEntrySize - 1] = copy_checked(out, reinterpret_cast<const uint8_t*>(&e));
#endif
}

// noinline: the firmware's boot scan and listing share one copy (smaller); `in` may be e's own bytes
__attribute__((noinline)) bool decode_event(const uint8_t in[kEventEntrySize], Event& e) {
    const uint8_t check = in[kEventEntrySize - 1], kind = in[2];  // read before the copy overwrites them
#if defined(__AVR__)
    // the top byte cleared through the pointer the copy leaves behind (4 B less)
    uint8_t* to = reinterpret_cast<uint8_t*>(&e);
    const uint8_t* from = in;
    uint8_t x = kEventCheck;
    uint8_t n = kEventEntrySize - 1;
    asm volatile(PSC_COPY_CHECKED "\n\tst %a[to], __zero_reg__" : PSC_COPY_OPERANDS : : "memory");
    return x == check && uint8_t(kind - 1) < uint8_t(EventKind::count) - 1;  // kind 1 .. count - 1
#else
    uint8_t* const to = reinterpret_cast<uint8_t*>(&e);
    const bool ok = copy_checked(to, in) == check && kind != 0 && kind < uint8_t(EventKind::count);
    to[kEventEntrySize - 1] = 0;  // the sample index's top byte
    return ok;
#endif
}

}  // namespace pscontrol
