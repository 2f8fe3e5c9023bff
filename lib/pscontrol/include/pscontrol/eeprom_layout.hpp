// The EEPROM layout (ATmega88: 512 bytes), shared by the firmware and `psctl eeprom-image`.
//
//   0x000  slot A: parameter record (28 bytes, 32 reserved)
//   0x020  slot B: parameter record
//   0x040  event ring: 32 entries of 8 bytes (to 0x13F)
//   0x140  free
//
// Parameter record (little-endian):
//   0  'P' 'S'        magic
//   2  version        kRecordVersion
//   3  seq (u16)      incremented by every save; the valid slot with the newer seq wins
//   5  algo, mode     (u8 each)
//   7  kr (u16), ti (u32), td (u32), tv (u16), eps (u16), w (u16), m (u16), wsrc (u8)   = raw values
//  26  CRC-16/CCITT-FALSE (u16) over bytes 0..25
// A save writes the slot that does not hold the newest record, so a power cut at any instant leaves the
// older record intact: on the next boot it is either the new one (CRC ok) or the old one. Never a mix.
//
// Event entry: seq (u16), sample (u24), kind (u8), arg (u8), check (u8 = 0xA5 ^ xor of bytes 0..6).
#pragma once
#include <stdint.h>

#include "pscontrol/param_table.hpp"

namespace pscontrol {

constexpr uint16_t kEepromSize = 512;
constexpr uint16_t kSlotAddress[2] = {0x000, 0x020};
constexpr uint8_t kRecordSize = 28;
constexpr uint8_t kRecordVersion = 1;
constexpr uint16_t kEventRingAddress = 0x040;
constexpr uint8_t kEventEntrySize = 8;
constexpr uint8_t kEventRingEntries = 32;

uint16_t crc16_ccitt(const uint8_t* data, uint16_t n, uint16_t crc = 0xFFFF);

void encode_record(const ParamSet& p, uint16_t seq, uint8_t out[kRecordSize]);
enum class RecordStatus : uint8_t { ok = 0, blank, bad_magic, bad_version, bad_crc, out_of_range };
// Decodes and validates; `p` and `seq` are written only when ok.
RecordStatus decode_record(const uint8_t in[kRecordSize], ParamSet& p, uint16_t& seq);

// Which slot to load (-1: neither is valid) given both decode results, and where the next save goes.
int newest_slot(RecordStatus a, uint16_t seq_a, RecordStatus b, uint16_t seq_b);
inline uint8_t save_slot(int newest) { return newest == 0 ? 1 : 0; }

enum class EventKind : uint8_t {
    none = 0,
    reset_power_on,
    reset_external,
    reset_brown_out,
    reset_watchdog,
    mode_auto,
    mode_manual,
    param_changed,  // arg: ParamId
    saved,          // arg: slot
    loaded,         // arg: slot
    defaults,
    eeprom_blank,
    eeprom_corrupt,  // arg: bit 0 slot A bad, bit 1 slot B bad
    sat_high,
    sat_low,
    sat_left,
    rx_overflow,
    bootloader,  // the reset was a request for the bootloader (`boot`, or avrdude's STK500 sync)
    upgraded,    // the bootloader has just written a new application
    count
};
// The names (host only): pscontrol/protocol_codes.hpp.

struct Event {
    uint16_t seq;
    uint32_t sample;  // 24 bits stored
    EventKind kind;
    uint8_t arg;
};
void encode_event(const Event& e, uint8_t out[kEventEntrySize]);
bool decode_event(const uint8_t in[kEventEntrySize], Event& e);  // false: blank or torn

}  // namespace pscontrol
