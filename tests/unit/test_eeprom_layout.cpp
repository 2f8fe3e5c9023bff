// The EEPROM record and event entries that the firmware writes and psctl eeprom-image produces.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "pscontrol/eeprom_layout.hpp"
#include "pscontrol/protocol_codes.hpp"  // event_name

using namespace pscontrol;

TEST(EepromLayout, Crc16IsCcittFalse) {
    const char* check = "123456789";  // the catalogue check value of CRC-16/CCITT-FALSE
    EXPECT_EQ(crc16_ccitt(reinterpret_cast<const uint8_t*>(check), 9), 0x29B1);
}

TEST(EepromLayout, LayoutFitsAndDoesNotOverlap) {
    EXPECT_LE(kSlotAddress[0] + kRecordSize, kSlotAddress[1]);
    EXPECT_LE(kSlotAddress[1] + kRecordSize, kEventRingAddress);
    EXPECT_LE(kEventRingAddress + kEventRingEntries * kEventEntrySize, kEepromSize);
}

TEST(EepromLayout, RecordRoundTripsEveryValidSet) {
    std::mt19937 rng(3);
    for (int k = 0; k < 5000; ++k) {
        ParamSet p;
        for (uint8_t i = 0; i < kParamCount; ++i) {
            const ParamInfo info = param_info(ParamId(i));
            p.v[i] = std::uniform_int_distribution<int32_t>(info.min, info.max)(rng);
        }
        uint8_t b[kRecordSize];
        const uint16_t seq = uint16_t(rng());
        encode_record(p, seq, b);
        ParamSet q;
        uint16_t s = 0;
        ASSERT_EQ(decode_record(b, q, s), RecordStatus::ok);
        EXPECT_EQ(s, seq);
        EXPECT_EQ(std::memcmp(p.v, q.v, sizeof p.v), 0);
    }
}

TEST(EepromLayout, EverySingleBitFlipIsDetected) {
    ParamSet p;
    default_params(p);
    uint8_t good[kRecordSize];
    encode_record(p, 42, good);
    for (int bit = 0; bit < kRecordSize * 8; ++bit) {
        uint8_t b[kRecordSize];
        std::memcpy(b, good, sizeof b);
        b[bit / 8] ^= uint8_t(1 << (bit % 8));
        ParamSet q = p;
        q.v[2] = -5;
        uint16_t s = 7;
        EXPECT_NE(decode_record(b, q, s), RecordStatus::ok) << bit;
        EXPECT_EQ(q.v[2], -5);  // nothing written
        EXPECT_EQ(s, 7);
    }
    uint8_t blank[kRecordSize];
    std::memset(blank, 0xFF, sizeof blank);
    ParamSet q;
    uint16_t s;
    EXPECT_EQ(decode_record(blank, q, s), RecordStatus::blank);
}

TEST(EepromLayout, ValidCrcButOutOfRangeValueIsRefused) {
    ParamSet p;
    default_params(p);
    p.set(ParamId::tv, 0);  // T_v = 0 is out of range
    uint8_t b[kRecordSize];
    encode_record(p, 1, b);
    ParamSet q;
    uint16_t s;
    EXPECT_EQ(decode_record(b, q, s), RecordStatus::out_of_range);
}

TEST(EepromLayout, NewestSlotWinsAcrossTheSequenceWrap) {
    const auto ok = RecordStatus::ok, bad = RecordStatus::bad_crc, blank = RecordStatus::blank;
    EXPECT_EQ(newest_slot(ok, 5, ok, 6), 1);
    EXPECT_EQ(newest_slot(ok, 7, ok, 6), 0);
    EXPECT_EQ(newest_slot(ok, 0xFFFF, ok, 0), 1);  // 0 follows 65535
    EXPECT_EQ(newest_slot(ok, 1, bad, 9), 0);
    EXPECT_EQ(newest_slot(blank, 0, ok, 3), 1);
    EXPECT_EQ(newest_slot(bad, 0, blank, 0), -1);
    EXPECT_EQ(save_slot(-1), 0);  // blank EEPROM: the first save goes to slot A
    EXPECT_EQ(save_slot(0), 1);
    EXPECT_EQ(save_slot(1), 0);
}

TEST(EepromLayout, EventEntriesRoundTripAndTornOnesAreRejected) {
    const Event e{513, 0x123456, EventKind::param_changed, 4};
    uint8_t b[kEventEntrySize];
    encode_event(e, b);
    Event d{};
    ASSERT_TRUE(decode_event(b, d));
    EXPECT_EQ(d.seq, 513);
    EXPECT_EQ(d.sample, 0x123456u);
    EXPECT_EQ(d.kind, EventKind::param_changed);
    EXPECT_EQ(d.arg, 4);
    for (int i = 0; i < kEventEntrySize; ++i) {
        uint8_t t[kEventEntrySize];
        std::memcpy(t, b, sizeof t);
        t[i] ^= 0x10;
        EXPECT_FALSE(decode_event(t, d)) << i;
    }
    uint8_t blank[kEventEntrySize];
    std::memset(blank, 0xFF, sizeof blank);
    EXPECT_FALSE(decode_event(blank, d));
    EXPECT_STREQ(event_name(EventKind::reset_watchdog), "watchdog");
}
