#include "pscontrol/eeprom_layout.hpp"

#include <string.h>

#include "pscontrol/flash_data.hpp"

namespace pscontrol {
namespace {

// Field widths of the record after the 5-byte header, in ParamId order.
const uint8_t kWidth[kParamCount] PSC_FLASH = {1, 1, 2, 4, 4, 2, 2, 2, 2, 1};

}  // namespace

uint16_t crc16_ccitt(const uint8_t* data, uint16_t n, uint16_t crc) {
    while (n--) {
        crc ^= uint16_t(*data++) << 8;
        for (uint8_t i = 0; i < 8; ++i) crc = uint16_t(crc & 0x8000 ? (crc << 1) ^ 0x1021 : crc << 1);
    }
    return crc;
}

void encode_record(const ParamSet& p, uint16_t seq, uint8_t out[kRecordSize]) {
    out[0] = 'P';
    out[1] = 'S';
    out[2] = kRecordVersion;
    out[3] = uint8_t(seq);
    out[4] = uint8_t(seq >> 8);
    uint8_t k = 5;
    for (uint8_t i = 0; i < kParamCount; ++i) {
        uint32_t v = uint32_t(p.v[i]);
        for (uint8_t b = psc_flash_byte(&kWidth[i]); b; --b, v >>= 8) out[k++] = uint8_t(v);
    }
    const uint16_t crc = crc16_ccitt(out, kRecordSize - 2);
    out[kRecordSize - 2] = uint8_t(crc);
    out[kRecordSize - 1] = uint8_t(crc >> 8);
}

RecordStatus decode_record(const uint8_t in[kRecordSize], ParamSet& p, uint16_t& seq) {
    bool blank = true;
    for (uint8_t i = 0; i < kRecordSize; ++i) blank = blank && in[i] == 0xFF;
    if (blank) return RecordStatus::blank;
    if (in[0] != 'P' || in[1] != 'S') return RecordStatus::bad_magic;
    if (in[2] != kRecordVersion) return RecordStatus::bad_version;
    const uint16_t crc = uint16_t(in[kRecordSize - 2] | (in[kRecordSize - 1] << 8));
    if (crc != crc16_ccitt(in, kRecordSize - 2)) return RecordStatus::bad_crc;
    ParamSet q;
    uint8_t k = 5;
    for (uint8_t i = 0; i < kParamCount; ++i) {
        uint32_t v = 0;
        const uint8_t w = psc_flash_byte(&kWidth[i]);
        for (uint8_t b = 0; b < w; ++b) v |= uint32_t(in[k++]) << (8 * b);
        q.v[i] = int32_t(v);
    }
    if (!params_in_range(q)) return RecordStatus::out_of_range;
    p = q;
    seq = uint16_t(in[3] | (in[4] << 8));
    return RecordStatus::ok;
}

int newest_slot(RecordStatus a, uint16_t seq_a, RecordStatus b, uint16_t seq_b) {
    const bool va = a == RecordStatus::ok, vb = b == RecordStatus::ok;
    if (va && vb) return int16_t(seq_b - seq_a) > 0 ? 1 : 0;  // wrap-around safe
    if (va) return 0;
    if (vb) return 1;
    return -1;
}

void encode_event(const Event& e, uint8_t out[kEventEntrySize]) {
    out[0] = uint8_t(e.seq);
    out[1] = uint8_t(e.seq >> 8);
    out[2] = uint8_t(e.sample);
    out[3] = uint8_t(e.sample >> 8);
    out[4] = uint8_t(e.sample >> 16);
    out[5] = uint8_t(e.kind);
    out[6] = e.arg;
    uint8_t x = 0xA5;
    for (uint8_t i = 0; i < 7; ++i) x ^= out[i];
    out[7] = x;
}

bool decode_event(const uint8_t in[kEventEntrySize], Event& e) {
    uint8_t x = 0xA5;
    for (uint8_t i = 0; i < 7; ++i) x ^= in[i];
    if (x != in[7] || in[5] == 0 || in[5] >= uint8_t(EventKind::count)) return false;
    e.seq = uint16_t(in[0] | (in[1] << 8));
    e.sample = uint32_t(in[2]) | (uint32_t(in[3]) << 8) | (uint32_t(in[4]) << 16);
    e.kind = EventKind(in[5]);
    e.arg = in[6];
    return true;
}

}  // namespace pscontrol
