#include "pscontrol/eeprom_layout.hpp"

#include <string.h>

namespace pscontrol {

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the record is the ParamSet's little-endian memory image");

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
    memcpy(out + kRecordHeader, p.v, sizeof p.v);
    const uint16_t crc = crc16_ccitt(out, kRecordSize - 2);
    out[kRecordSize - 2] = uint8_t(crc);
    out[kRecordSize - 1] = uint8_t(crc >> 8);
}

RecordStatus decode_record(const uint8_t in[kRecordSize], ParamSet& p, uint16_t& seq) {
    uint8_t all = 0xFF;
    for (uint8_t i = 0; i < kRecordSize; ++i) all &= in[i];
    if (all == 0xFF) return RecordStatus::blank;
    if (in[0] != 'P' || in[1] != 'S') return RecordStatus::bad_magic;
    if (in[2] != kRecordVersion) return RecordStatus::bad_version;
    const uint16_t crc = uint16_t(in[kRecordSize - 2] | (in[kRecordSize - 1] << 8));
    if (crc != crc16_ccitt(in, kRecordSize - 2)) return RecordStatus::bad_crc;
    // the table's ranges, checked on the record's bytes: no second ParamSet on the (AVR's small) stack
    for (uint8_t i = 0; i < kParamCount; ++i) {
        int32_t v;
        memcpy(&v, in + kRecordHeader + 4 * i, 4);
        const ParamInfo info = param_info(ParamId(i));
        if (v < info.min || v > info.max) return RecordStatus::out_of_range;
    }
    memcpy(p.v, in + kRecordHeader, sizeof p.v);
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

namespace {
uint8_t event_check(const uint8_t* b) {
    uint8_t x = kEventCheck;
    for (uint8_t i = 0; i < kEventEntrySize - 1; ++i) x ^= b[i];
    return x;
}
}  // namespace

void encode_event(const Event& e, uint8_t out[kEventEntrySize]) {
    memcpy(out, &e, kEventEntrySize - 1);
    out[kEventEntrySize - 1] = event_check(out);
}

bool decode_event(const uint8_t in[kEventEntrySize], Event& e) {
    const uint8_t kind = in[2];
    if (event_check(in) != in[kEventEntrySize - 1] || kind == 0 || kind >= uint8_t(EventKind::count)) return false;
    memcpy(&e, in, kEventEntrySize - 1);
    reinterpret_cast<uint8_t*>(&e)[kEventEntrySize - 1] = 0;  // the sample index's top byte
    return true;
}

}  // namespace pscontrol
