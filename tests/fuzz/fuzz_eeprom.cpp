// The EEPROM layout of lib/psapp (the firmware's store and event log, `psctl eeprom-image`): a parameter
// record and event entries decoded from arbitrary bytes.
// Checks beyond "no crash": check_record agrees with the layout's rules checked independently (blank,
// version, CRC-16/CCITT-FALSE computed here, every value in its range); a record that decodes re-encodes
// to the same 45 bytes; an event entry that decodes re-encodes to the same 8 bytes, decodes the same in
// place, and has a defined kind; newest_slot picks a valid slot, the newer one of two.
#include <cstdint>
#include <cstring>

#include "fuzz_check.hpp"
#include "psapp/eeprom_layout.hpp"

using namespace pscontrol;

namespace {

// CRC-16/CCITT-FALSE, written from its definition (poly 0x1021, init 0xFFFF, no reflection, no xorout)
uint16_t reference_crc(const uint8_t* p, size_t n) {
    uint32_t crc = 0xFFFF;
    for (size_t i = 0; i < n; ++i)
        for (int bit = 7; bit >= 0; --bit) {
            const bool in = (p[i] >> bit) & 1, top = (crc >> 15) & 1;
            crc = (crc << 1) & 0xFFFF;
            if (in != top) crc ^= 0x1021;
        }
    return uint16_t(crc);
}

RecordStatus reference_status(const uint8_t* r) {
    bool blank = true;
    for (unsigned i = 0; i < kRecordSize; ++i) blank = blank && r[i] == 0xFF;
    if (blank) return RecordStatus::blank;
    if (r[0] != kRecordVersion) return RecordStatus::bad_version;
    const uint16_t crc = reference_crc(r, kRecordSize - 2);
    if (r[kRecordSize - 2] != (crc >> 8) || r[kRecordSize - 1] != (crc & 0xFF)) return RecordStatus::bad_crc;
    for (unsigned i = 0; i < kParamCount; ++i) {
        const uint8_t* b = r + kRecordHeader + 4 * i;
        const int32_t v = int32_t(uint32_t(b[0]) | uint32_t(b[1]) << 8 | uint32_t(b[2]) << 16 | uint32_t(b[3]) << 24);
        if (v < param_min(ParamId(i)) || v > param_max(ParamId(i))) return RecordStatus::out_of_range;
    }
    return RecordStatus::ok;
}

void check_record_bytes(const uint8_t* in, uint16_t& seq_out, RecordStatus& status_out) {
    const RecordStatus want = reference_status(in);
    const RecordStatus got = check_record(in);
    FUZZ_CHECK(got == want, "check_record %u, the reference %u", unsigned(got), unsigned(want));
    ParamSet p;
    std::memset(&p, 0x5A, sizeof p);
    uint16_t seq = 0x5A5A;
    FUZZ_CHECK(decode_record(in, p, seq) == got, "decode_record and check_record disagree");
    status_out = got;
    seq_out = seq;
    if (got != RecordStatus::ok) {
        ParamSet untouched;
        std::memset(&untouched, 0x5A, sizeof untouched);
        FUZZ_CHECK(std::memcmp(&p, &untouched, sizeof p) == 0 && seq == 0x5A5A, "written on error");
        return;
    }
    FUZZ_CHECK(params_in_range(p), "a valid record with a value out of range");
    FUZZ_CHECK(seq == record_seq(in), "seq");
    uint8_t again[kRecordSize];
    encode_record(p, seq, again);
    FUZZ_CHECK(std::memcmp(again, in, kRecordSize) == 0, "a decoded record does not re-encode to its bytes");
}

void check_event_bytes(const uint8_t* in) {
    Event e;
    const bool ok = decode_event(in, e);
    // the same entry decoded in place (the firmware's boot scan does that)
    Event inplace;
    std::memcpy(&inplace, in, kEventEntrySize);
    const bool ok2 = decode_event(reinterpret_cast<const uint8_t*>(&inplace), inplace);
    FUZZ_CHECK(ok == ok2, "in place: %d, copied: %d", ok2, ok);
    uint8_t x = kEventCheck;
    for (unsigned i = 0; i + 1 < kEventEntrySize; ++i) x ^= in[i];
    const bool want = x == in[kEventEntrySize - 1] && in[2] >= 1 && in[2] < uint8_t(EventKind::count);
    FUZZ_CHECK(ok == want, "decode_event %d, the reference %d (kind %u)", ok, want, in[2]);
    if (!ok) return;
    FUZZ_CHECK(std::memcmp(&e, &inplace, sizeof e) == 0, "in place decodes differently");
    FUZZ_CHECK(e.sample < (1u << 24), "sample %u beyond 24 bits", unsigned(e.sample));
    FUZZ_CHECK(e.seq == uint16_t(in[0] | in[1] << 8) && uint8_t(e.kind) == in[2] && e.arg == in[3], "fields");
    uint8_t again[kEventEntrySize];
    encode_event(e, again);
    FUZZ_CHECK(std::memcmp(again, in, kEventEntrySize) == 0, "a decoded entry does not re-encode to its bytes");
}

}  // namespace

// Input: up to two records (slot A, slot B), then event entries.
extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static const bool crc_ok = [] {
        const uint8_t check[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
        // the catalogue's check value of CRC-16/CCITT-FALSE, for both
        return reference_crc(check, 9) == 0x29B1 && crc16_ccitt(check, 9) == 0x29B1;
    }();
    FUZZ_CHECK(crc_ok, "CRC-16/CCITT-FALSE of '123456789' is not 0x29B1");
    uint16_t seq[2] = {0, 0};
    RecordStatus st[2] = {RecordStatus::blank, RecordStatus::blank};
    size_t at = 0;
    for (int slot = 0; slot < 2 && size - at >= kRecordSize; ++slot, at += kRecordSize)
        check_record_bytes(data + at, seq[slot], st[slot]);
    const int8_t newest = newest_slot(st[0], seq[0], st[1], seq[1]);
    const bool va = st[0] == RecordStatus::ok, vb = st[1] == RecordStatus::ok;
    if (!va && !vb) FUZZ_CHECK(newest == -1, "newest %d of two invalid slots", newest);
    else if (va != vb) FUZZ_CHECK(newest == (va ? 0 : 1), "newest %d: the invalid slot", newest);
    else FUZZ_CHECK(newest == 0 || newest == 1, "newest %d", newest);
    if (va && vb && seq[0] != seq[1] && uint16_t(seq[0] - seq[1]) != 0x8000)
        FUZZ_CHECK(seq_newer(seq[newest], seq[1 - newest]), "slot %d's seq %u is not the newer", newest, seq[newest]);
    for (; size - at >= kEventEntrySize; at += kEventEntrySize) check_event_bytes(data + at);
    return 0;
}
