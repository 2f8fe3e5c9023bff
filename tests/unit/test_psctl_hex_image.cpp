// `psctl flash` checks the image before it resets the board: every kind of broken or foreign HEX file is
// refused with its line, and the real application images pass for their own chip only.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>

#include "hex_image.hpp"

using namespace psctl;

namespace {
std::string error_of(const std::string& text) {
    try {
        parse_intel_hex(text, "a.hex");
    } catch (const std::invalid_argument& e) {
        return e.what();
    }
    return "";
}
std::string check_error(const std::string& path, const std::string& part) {
    try {
        check_application_hex(path, app_area(part));
    } catch (const std::invalid_argument& e) {
        return e.what();
    }
    return "";
}
const std::string kEnd = ":00000001FF\n";
}  // namespace

TEST(PsctlHexImage, ApplicationAreaIsFlashLessBootSectionLessRecordPage) {
    // the datasheet's flash and SPM page sizes, psboot's 1 KB boot section (docs/bootloader.md)
    EXPECT_EQ(app_area("m168").app_limit, 16384u - 1024 - 128);
    EXPECT_EQ(app_area("atmega168").app_limit, 16384u - 1024 - 128);
    EXPECT_EQ(app_area("ATmega88").app_limit, 8192u - 1024 - 64);
    EXPECT_EQ(app_area("m328p").app_limit, 32768u - 1024 - 128);
    EXPECT_EQ(app_area("m168").mcu, "atmega168");
    try {
        app_area("m644");
        FAIL() << "an unknown part was accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("--part m644: psboot is not built for it (one of: m88, m168, m328p)"),
                  std::string::npos) << e.what();
    }
}

TEST(PsctlHexImage, ParsesRecordsAndExtendedAddresses) {
    const auto s = parse_intel_hex(":020000000C945E\n:02000400FFFFFC\r\n" + kEnd, "a.hex");
    EXPECT_EQ(s.lowest, 0u);
    EXPECT_EQ(s.end, 6u);
    EXPECT_EQ(s.data_bytes, 4u);
    EXPECT_EQ(s.word0, 0x940C);
    // extended linear address 0x0001: the data lands at 0x10000
    const auto e = parse_intel_hex(":020000040001F9\n:0100000000FF\n" + kEnd, "a.hex");
    EXPECT_EQ(e.lowest, 0x10000u);
}

TEST(PsctlHexImage, NamesTheLineOfEveryKindOfDamage) {
    EXPECT_NE(error_of(":020000000C945F\n" + kEnd).find("a.hex:1: bad checksum (0x5F, the data give 0x5E)"), std::string::npos)
        << error_of(":020000000C945F\n" + kEnd);
    EXPECT_NE(error_of(":020000000C945E\n020000000C9466\n" + kEnd).find("a.hex:2: not an Intel HEX record"), std::string::npos);
    EXPECT_NE(error_of(":0200\n" + kEnd).find("a.hex:1: truncated record"), std::string::npos);
    EXPECT_NE(error_of(":020000000C94\n" + kEnd).find("a.hex:1: the record says 2 data bytes, has 1"), std::string::npos);
    EXPECT_NE(error_of(":030000000C945D\n" + kEnd).find("a.hex:1: the record says 3 data bytes, has 2"), std::string::npos);
    EXPECT_NE(error_of(":02000000GC945E\n" + kEnd).find("a.hex:1: not a hex digit"), std::string::npos);
    EXPECT_NE(error_of(":020000000C945E\n").find("a.hex: no end record"), std::string::npos);
    EXPECT_NE(error_of(":020000000C945E\n" + kEnd + ":020000000C945E\n").find("a.hex:3: data after the end record"),
              std::string::npos);
    EXPECT_NE(error_of(kEnd).find("a.hex: no data in the image"), std::string::npos);
    EXPECT_NE(error_of("").find("no end record"), std::string::npos);
    EXPECT_NE(error_of(":00000006FA\n" + kEnd).find("a.hex:1: unknown record type 6"), std::string::npos);
    EXPECT_EQ(error_of(":020000000C945E\n" + kEnd), "");
}

// Found by tests/fuzz/fuzz_psctl_hex: a record at 0xFFFFFFF8 (extended address 0xFFFF, offset 0xFFF8) with
// 16 bytes ended at 0x1_0000_0008, which wrapped to 8: the image "ended" at 8 and passed the area check
// with 16 bytes at the top of the address space. Such a record is refused with its line.
TEST(PsctlHexImage, DataBeyondThe32BitAddressSpaceIsRefused) {
    const std::string vectors = ":0400000019C020C043\n", high = ":02000004FFFFFC\n";
    EXPECT_EQ(error_of(vectors + high + ":10FFF800AAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAA59\n" + kEnd),
              "a.hex:3: data beyond the 32-bit address space");
    // [lowest, end) is 32-bit: data up to 0xFFFFFFFE passes, a byte at 0xFFFFFFFF (end 2^32) does not
    const auto s = parse_intel_hex(high + ":01FFFE00AA58\n" + kEnd, "a.hex");
    EXPECT_EQ(s.lowest, 0xFFFFFFFEu);
    EXPECT_EQ(s.end, 0xFFFFFFFFu);
    EXPECT_EQ(error_of(high + ":01FFFF00AA57\n" + kEnd), "a.hex:2: data beyond the 32-bit address space");
}

TEST(PsctlHexImage, TheBuiltImagesPassForTheirOwnChipOnly) {
    const std::string fw = PSC_FW_DIR;
    EXPECT_EQ(check_error(fw + "/pscontrol.hex", "m88"), "");
    EXPECT_EQ(check_error(fw + "/pscontrol-atmega168.hex", "m168"), "");
    // the application for the ATmega168 on an ATmega88: too big, and jmp vectors it does not have
    EXPECT_NE(check_error(fw + "/pscontrol-atmega168.hex", "m88").find("past the application area of the atmega88 (0x0000 .. 0x1BBF"),
              std::string::npos) << check_error(fw + "/pscontrol-atmega168.hex", "m88");
    // the ATmega88 product image (1-word vectors) on the ATmega168
    EXPECT_NE(check_error(fw + "/pscontrol.hex", "m168").find("built for another chip: 1-word (rjmp) interrupt vectors"),
              std::string::npos) << check_error(fw + "/pscontrol.hex", "m168");
    EXPECT_EQ(check_error(fw + "/controller_bench.hex", "m88"), "");
    // the bootloader is not an application
    EXPECT_NE(check_error(fw + "/psboot.hex", "m88").find("past the application area of the atmega88 (0x0000 .. 0x1BBF"),
              std::string::npos) << check_error(fw + "/psboot.hex", "m88");
    EXPECT_NE(check_error(fw, "m168").find("is a directory"), std::string::npos);
    EXPECT_NE(check_error(fw + "/no-such.hex", "m168").find("cannot read the image"), std::string::npos);
}

TEST(PsctlHexImage, AnImageThatDoesNotStartAtZeroIsNoApplication) {
    const std::string path = "/tmp/psctl-test-" + std::to_string(getpid()) + "-at100.hex";
    std::ofstream(path) << ":040100000C946600F5\n" << kEnd;  // a valid record, at 0x0100
    EXPECT_NE(check_error(path, "m168").find("starts at 0x0100, not 0"), std::string::npos) << check_error(path, "m168");
    std::remove(path.c_str());
}
