// The harness's facts per device (from libsimavr, never literals in the harness) checked against the
// datasheets, and psboot built for each device through the harness's UART: the ATmega168 and ATmega328P
// builds of the same sources (build/fw/psboot-<mcu>.hex, pscontrol-<mcu>.hex/.elf).
#include <gtest/gtest.h>

#include <algorithm>
#include <ostream>
#include <string>
#include <vector>

#include "boot_format.h"
#include "pssim/board.hpp"
#include "pssim/simulator.hpp"
#include "stk500_client.hpp"

using namespace pssim;

namespace {

// The datasheets (ATmega48A/PA/88A/PA/168A/PA/328/P, "Memories" and "Register Summary"), written out
// here independently of simavr and avr-libc.
struct Datasheet {
    const char* mcu;
    uint16_t ramend;
    uint32_t flash, eeprom;
    uint16_t page;
    uint8_t signature[3];
};
constexpr Datasheet kDevices[] = {
    {"atmega88", 0x4FF, 8192, 512, 64, {0x1E, 0x93, 0x0A}},
    {"atmega168", 0x4FF, 16384, 512, 128, {0x1E, 0x94, 0x06}},
    {"atmega328p", 0x8FF, 32768, 1024, 128, {0x1E, 0x95, 0x0F}},
};

std::string fw(const std::string& name) { return std::string(FW_DIR) + "/" + name; }

}  // namespace

TEST(DeviceFacts, SramFlashEepromAndRegistersMatchTheDatasheet) {
    for (const Datasheet& d : kDevices) {
        Simulator sim(8000000, d.mcu);
        const DeviceFacts& f = sim.device();
        EXPECT_EQ(f.mcu, d.mcu);
        EXPECT_EQ(f.sram_start, 0x100) << d.mcu;
        EXPECT_EQ(f.ramend, d.ramend) << d.mcu;
        EXPECT_EQ(f.sram_bytes(), d.ramend - 0xFF) << d.mcu;
        EXPECT_EQ(f.flash_bytes, d.flash) << d.mcu;
        EXPECT_EQ(sim.flash_size(), d.flash) << d.mcu;
        EXPECT_EQ(f.eeprom_bytes, d.eeprom) << d.mcu;
        EXPECT_EQ(f.spm_page_bytes, d.page) << d.mcu;
        // MCUSR 0x34, SPMCSR 0x37, SPL/SPH 0x3D/0x3E in I/O space (+0x20 in data space); PORF bit 0,
        // EXTRF bit 1; SPMCSR: SPMEN bit 0, PGERS 1, PGWRT 2, BLBSET 3, RWWSRE 4
        EXPECT_EQ(f.mcusr, 0x54) << d.mcu;
        EXPECT_EQ(f.spmcsr, 0x57) << d.mcu;
        EXPECT_EQ(f.spl, 0x5D) << d.mcu;
        EXPECT_EQ(f.sph, 0x5E) << d.mcu;
        EXPECT_EQ(f.porf, 0x01) << d.mcu;
        EXPECT_EQ(f.extrf, 0x02) << d.mcu;
        EXPECT_EQ(f.spmen | f.pgers << 8 | f.pgwrt << 16 | uint32_t(f.blbset) << 24, 0x08040201u) << d.mcu;
        EXPECT_EQ(f.rwwsre, 0x10) << d.mcu;
        EXPECT_EQ(sim.stack_report().ramend, d.ramend) << d.mcu;
    }
}

TEST(DeviceFacts, PowerOnPaintsTheWholeSramOfEachDevice) {
    for (const Datasheet& d : kDevices) {
        Simulator sim(8000000, d.mcu);
        sim.power_on();
        for (uint32_t a = 0x100; a <= d.ramend; ++a)
            ASSERT_EQ(sim.data(uint16_t(a)), Simulator::kSramPattern) << d.mcu << " at 0x" << std::hex << a;
        EXPECT_EQ(sim.data(0x54), 0x01) << d.mcu;  // MCUSR = PORF
    }
}

// The application image of the ATmega328P (2 KB SRAM) in the harness: its stack starts at RAMEND 0x8FF
// (avr-libc's crt), so the paint and the high-water mark must cover up to 0x8FF; with the ATmega168's
// 0x4FF the report was wrong (the stack lies above it). The same sources on the ATmega168 leave 1 KB less.
TEST(DeviceFacts, StackReportOfThe328pImageUsesItsRamend) {
    auto run = [](const std::string& image) {
        Board board(BoardOptions{image, "", "", false, ""});
        board.start();
        board.uart().send_line("status", 0.3);
        board.sim().run_until(1.0);
        EXPECT_FALSE(board.sim().stack_report().overflowed) << image;
        return board.sim().stack_report();
    };
    const StackReport r328 = run(fw("pscontrol-atmega328p.elf"));
    const StackReport r168 = run(fw("pscontrol-atmega168.elf"));
    EXPECT_EQ(r328.ramend, 0x8FF);
    EXPECT_EQ(r168.ramend, 0x4FF);
    // the stack was used, below RAMEND and above the end of .bss; on the ATmega328P it lies in the upper
    // kilobyte (a few hundred bytes deep), which a paint that ends at 0x4FF never sees
    EXPECT_LT(r328.high_water, 0x8FF);
    EXPECT_GT(r328.high_water, 0x4FF + 256);
    EXPECT_EQ(r328.bss_end, r168.bss_end);  // the same .data/.bss
    EXPECT_LT(r168.high_water, 0x4FF);
    EXPECT_GT(r168.high_water, r168.bss_end);
    // the same program: the same depth of stack, 1024 bytes more free on the ATmega328P
    EXPECT_NEAR(r328.free_bytes() - r168.free_bytes(), 1024, 16);
}

// ---- psboot on the ATmega168 and the ATmega328P ----

namespace {

struct Part {
    const char* mcu;
    uint32_t boot_start;  // flash - 1 KB
    uint8_t signature[3];
};

void PrintTo(const Part& p, std::ostream* os) { *os << p.mcu; }

class PsbootOn : public ::testing::TestWithParam<Part> {
protected:
    static constexpr uint16_t kPage = 128;
    PsbootOn()
        : board(BoardOptions{"", fw(std::string("psboot-") + GetParam().mcu + ".hex"), "", false, GetParam().mcu}),
          client(board) {
        board.uart().on_line([this](double, const std::string& l) { lines.push_back(l); });
        board.start();
        board.sim().run_for(0.01);
    }
    std::vector<uint8_t> flash(uint32_t from, uint32_t n) {
        const uint8_t* f = board.sim().avr()->flash;
        return std::vector<uint8_t>(f + from, f + from + n);
    }
    uint16_t record_magic() {
        const auto r = flash(GetParam().boot_start - kPage, 2);
        return uint16_t(r[0] | r[1] << 8);
    }
    bool app_ready_within(double seconds) {
        lines.clear();
        const double end = board.sim().time() + seconds;
        while (board.sim().time() < end) {
            board.sim().run_for(0.01);
            for (const auto& l : lines)
                if (l.find("pscontrol") != std::string::npos && l.find("ready") != std::string::npos) return true;
        }
        return false;
    }
    Board board;
    stk::Client client;
    std::vector<std::string> lines;
};

}  // namespace

TEST_P(PsbootOn, SitsInTheBootSectionAndAnswersItsSignature) {
    EXPECT_EQ(board.sim().boot_address(), GetParam().boot_start);
    std::vector<uint8_t> sig;
    ASSERT_TRUE(client.in_sync_ok({0x75, 0x20}, 3, &sig));
    EXPECT_EQ(sig, std::vector<uint8_t>(GetParam().signature, GetParam().signature + 3));
}

TEST_P(PsbootOn, WritesTheTopApplicationPageAndRefusesTheRecordAndTheBootSection) {
    // the last page of the application area, just under the validity record: on the ATmega328P above
    // 16 KB, where a 14-bit address (the ATmega168's) would wrap
    const uint32_t top = GetParam().boot_start - 2 * kPage;
    std::vector<uint8_t> page(kPage);
    for (size_t i = 0; i < page.size(); ++i) page[i] = uint8_t(i * 7 + 3);
    ASSERT_TRUE(client.begin());
    EXPECT_TRUE(client.program_page('F', top, page.data(), kPage));
    EXPECT_EQ(flash(top, kPage), page);
    std::vector<uint8_t> back;
    ASSERT_TRUE(client.read('F', top, kPage, back));
    EXPECT_EQ(back, page);
    const auto boot_before = flash(GetParam().boot_start, 1024);
    EXPECT_FALSE(client.program_page('F', top + kPage, page.data(), kPage));          // the record page
    EXPECT_FALSE(client.program_page('F', GetParam().boot_start, page.data(), kPage));  // the boot section
    EXPECT_EQ(flash(GetParam().boot_start, 1024), boot_before);
    EXPECT_EQ(record_magic(), BOOT_RECORD_IN_PROGRESS);  // an upload began and did not end
}

TEST_P(PsbootOn, UploadsVerifiesAndStartsTheApplicationOfTheDevice) {
    const auto image = stk::read_hex(fw(std::string("pscontrol-") + GetParam().mcu + ".hex"));
    ASSERT_TRUE(client.begin());
    ASSERT_TRUE(client.write_flash(image, kPage));
    ASSERT_TRUE(client.verify_flash(image, kPage));
    ASSERT_TRUE(client.end());
    EXPECT_EQ(record_magic(), BOOT_RECORD_VALID);
    EXPECT_TRUE(app_ready_within(0.3));
    board.power_cycle();  // and again after a power cycle, once the 1 s listening is over
    EXPECT_TRUE(app_ready_within(1.5));
}

TEST_P(PsbootOn, RefusesATruncatedImageOfTheDevice) {
    auto image = stk::read_hex(fw(std::string("pscontrol-") + GetParam().mcu + ".hex"));
    image.resize(400 * 16);  // `head -400`: the descriptor at 0x58 says it is longer
    ASSERT_TRUE(client.begin());
    ASSERT_TRUE(client.write_flash(image, kPage));
    EXPECT_FALSE(client.end());
    EXPECT_EQ(record_magic(), BOOT_RECORD_IN_PROGRESS);
    board.power_cycle();
    EXPECT_FALSE(app_ready_within(2.0));
}

INSTANTIATE_TEST_SUITE_P(Devices, PsbootOn,
                         ::testing::Values(Part{"atmega168", 0x3C00, {0x1E, 0x94, 0x06}},
                                           Part{"atmega328p", 0x7C00, {0x1E, 0x95, 0x0F}}),
                         [](const auto& info) { return std::string(info.param.mcu); });
