// psctl's decoding of the firmware's numeric replies (tools/psctl/src/reply_decode.cpp) against the
// names docs/protocol.md gives.
#include <gtest/gtest.h>

#include "reply_decode.hpp"

using namespace psctl;

TEST(PsctlReplyDecode, VersionNamesProtocolAndChip) {
    FirmwareId id;
    ASSERT_TRUE(parse_firmware_id("pscontrol 0.3.0 p3 atmega88", id));
    EXPECT_EQ(id.version, "0.3.0");
    EXPECT_EQ(id.protocol, 3);
    EXPECT_EQ(id.mcu, "atmega88");
    ASSERT_TRUE(parse_firmware_id("pscontrol 0.1.0", id));  // before the protocol had a number
    EXPECT_EQ(id.protocol, 1);
    EXPECT_EQ(id.mcu, "");
    EXPECT_FALSE(parse_firmware_id("HELLO SIMAVR", id));
    EXPECT_FALSE(parse_firmware_id("pscontrol 0.3.0 px atmega88", id));
}

TEST(PsctlReplyDecode, ErrorsByName) {
    EXPECT_EQ(error_text("err 2"), "out of range");
    EXPECT_EQ(error_text("err 10"), "input lost (receive buffer overflow)");
    EXPECT_EQ(error_text("err 22"), "gain too high for fixed point");
    EXPECT_EQ(error_text("err 15"), "error 15 (unknown to this psctl)");
    EXPECT_EQ(error_text("err 99"), "error 99 (unknown to this psctl)");
    EXPECT_EQ(error_text("err"), "refused");
    EXPECT_EQ(error_text("err out of range"), "out of range");  // words pass through
}

TEST(PsctlReplyDecode, EventsByName) {
    EXPECT_EQ(event_text("ev 12 345 8 0"), "ev seq=12 n=345 saved slot=0");
    EXPECT_EQ(event_text("ev 13 346 8 1"), "ev seq=13 n=346 saved slot=1");
    EXPECT_EQ(event_text("ev 3 0 1 0"), "ev seq=3 n=0 power-on");
    EXPECT_EQ(event_text("ev 4 10 7 2"), "ev seq=4 n=10 param kr");
    EXPECT_EQ(event_text("ev 5 10 12 3"), "ev seq=5 n=10 eeprom-corrupt bits=3");
    EXPECT_EQ(event_text("ev 6 10 17 0"), "ev seq=6 n=10 upgraded");
    EXPECT_EQ(event_text("ev 6 10 16 0"), "ev seq=6 n=10 bootloader");
    EXPECT_EQ(event_text("ev 6 10 18 0"), "ev seq=6 n=10 kind-18");  // EventKind::count
    EXPECT_EQ(event_text("ev 7 10 40 5"), "ev seq=7 n=10 kind-40 arg=5");
    EXPECT_EQ(event_text("ev x"), "ev x");
}

// Found by tests/fuzz/fuzz_reply: only the protocol's own "ev SEQ SAMPLE KIND ARG" is decoded; a line with
// more words or numbers wider than their fields is shown as it came.
TEST(PsctlReplyDecode, EventLinesTheProtocolDoesNotDefineAreNotDecoded) {
    EXPECT_EQ(event_text("ev 12 345 8 0 junk"), "ev 12 345 8 0 junk");
    EXPECT_EQ(event_text("ev 65536 345 8 0"), "ev 65536 345 8 0");   // seq is 16 bits
    EXPECT_EQ(event_text("ev 12 345 264 0"), "ev 12 345 264 0");     // kind is a byte (264 = 256 + saved)
    EXPECT_EQ(event_text("ev 12 345 8 256"), "ev 12 345 8 256");     // arg is a byte
    EXPECT_EQ(event_text("ev 65535 16777215 12 255"), "ev seq=65535 n=16777215 eeprom-corrupt bits=255");  // the widest
}

// Bit 7 of the arg: the operator panel made the change (param, mode-auto/-manual, saved only).
TEST(PsctlReplyDecode, EventsFromThePanel) {
    EXPECT_EQ(event_text("ev 8 11 7 130"), "ev seq=8 n=11 param kr source=panel");
    EXPECT_EQ(event_text("ev 9 12 5 128"), "ev seq=9 n=12 mode-auto source=panel");
    EXPECT_EQ(event_text("ev 9 12 6 128"), "ev seq=9 n=12 mode-manual source=panel");
    EXPECT_EQ(event_text("ev 10 13 8 129"), "ev seq=10 n=13 saved slot=1 source=panel");
    EXPECT_EQ(event_text("ev 11 14 12 131"), "ev seq=11 n=14 eeprom-corrupt bits=131");  // not a panel kind
    EXPECT_EQ(event_text("ev 12 15 7 9"), "ev seq=12 n=15 param wsrc");
}

TEST(PsctlReplyDecode, StatusResetCauseByName) {
    EXPECT_EQ(status_text("mode=auto w=0 y=0 m=0 sat=0 n=10 drop=0,0,0,0,0 reset=1"),
              "mode=auto w=0 y=0 m=0 sat=0 n=10 drop=0,0,0,0,0 reset=power-on");
    EXPECT_EQ(status_text("mode=auto reset=16"), "mode=auto reset=bootloader");
    EXPECT_EQ(status_text("mode=auto reset=4 more"), "mode=auto reset=watchdog more");
    EXPECT_EQ(status_text("mode=auto reset=0"), "mode=auto reset=unknown");
    EXPECT_EQ(status_text("mode=auto reset=9"), "mode=auto reset=9");
    // found by tests/fuzz/fuzz_reply: 257 is no reset cause (it was read as its low byte, 1: power-on)
    EXPECT_EQ(status_text("mode=auto reset=257"), "mode=auto reset=257");
    EXPECT_EQ(status_text("mode=auto reset=272"), "mode=auto reset=272");  // 256 + bootloader
}
