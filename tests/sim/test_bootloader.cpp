// psboot's STK500v1 protocol through the harness's UART (bytes injected at the line rate), on the
// ATmega88 build with no application: the bootloader must stay, answer avrdude's commands, and write
// nothing for garbage or for addresses outside the application area.
#include <gtest/gtest.h>

#include <cstdio>
#include <simavr/sim_avr.h>

#include <algorithm>
#include <random>
#include <string>
#include <vector>

#include "boot_format.h"
#include "pssim/board.hpp"
#include "stk500_client.hpp"

using namespace pssim;

namespace {

struct BootBoard {
    Board board{BoardOptions{"", BOOT_M88_HEX, "", false, "atmega88"}};
    std::vector<uint8_t> rx;
    BootBoard() {
        board.uart().on_byte([this](uint64_t, uint8_t b) { rx.push_back(b); });
        board.start();
        board.sim().run_for(0.01);
    }
    std::vector<uint8_t> exchange(const std::string& bytes, double seconds = 0.05) {
        rx.clear();
        board.uart().send(bytes, board.sim().time());
        board.sim().run_for(seconds);
        return rx;
    }
    std::vector<uint8_t> flash(uint32_t from, uint32_t n) {
        const uint8_t* f = board.sim().avr()->flash;
        return std::vector<uint8_t>(f + from, f + from + n);
    }
};

std::string cmd(std::initializer_list<int> bytes) {
    std::string s;
    for (int b : bytes) s.push_back(char(b));
    return s;
}

}  // namespace

TEST(Bootloader, AnswersSyncParametersAndTheATmega88Signature) {
    BootBoard b;
    EXPECT_EQ(b.exchange(cmd({0x30, 0x20})), (std::vector<uint8_t>{0x14, 0x10}));
    EXPECT_EQ(b.exchange(cmd({0x41, 0x81, 0x20})), (std::vector<uint8_t>{0x14, 0x08, 0x10}));
    EXPECT_EQ(b.exchange(cmd({0x75, 0x20})), (std::vector<uint8_t>{0x14, 0x1E, 0x93, 0x0A, 0x10}));
    EXPECT_EQ(b.exchange(cmd({0x56, 0x30, 0x00, 0x02, 0x00, 0x20})), (std::vector<uint8_t>{0x14, 0x0A, 0x10}));
    // a command without CRC_EOP is not executed: NOSYNC, and the next sync is answered normally
    EXPECT_EQ(b.exchange(cmd({0x75, 0x21})), (std::vector<uint8_t>{0x15}));
    EXPECT_EQ(b.exchange(cmd({0x30, 0x20})), (std::vector<uint8_t>{0x14, 0x10}));
}

TEST(Bootloader, ProgramsAndReadsBackAFlashPageAndEeprom) {
    BootBoard b;
    b.exchange(cmd({0x50, 0x20}));  // enter programming mode
    std::string page;
    for (int i = 0; i < 64; ++i) page.push_back(char(i * 7 + 1));
    b.exchange(cmd({0x55, 0x20, 0x00, 0x20}));  // word address 0x20 = byte 0x40
    EXPECT_EQ(b.exchange(cmd({0x64, 0x00, 0x40, 'F'}) + page + " "), (std::vector<uint8_t>{0x14, 0x10}));
    EXPECT_EQ(b.flash(0x40, 64), std::vector<uint8_t>(page.begin(), page.end()));
    b.exchange(cmd({0x55, 0x20, 0x00, 0x20}));
    const auto back = b.exchange(cmd({0x74, 0x00, 0x40, 'F', 0x20}));
    ASSERT_EQ(back.size(), 66u);
    EXPECT_EQ(std::vector<uint8_t>(back.begin() + 1, back.end() - 1), std::vector<uint8_t>(page.begin(), page.end()));
    // EEPROM: word address 8 = byte 16
    b.exchange(cmd({0x55, 0x08, 0x00, 0x20}));
    EXPECT_EQ(b.exchange(cmd({0x64, 0x00, 0x04, 'E', 0xDE, 0xAD, 0xBE, 0xEF, 0x20})), (std::vector<uint8_t>{0x14, 0x10}));
    b.exchange(cmd({0x55, 0x08, 0x00, 0x20}));
    EXPECT_EQ(b.exchange(cmd({0x74, 0x00, 0x04, 'E', 0x20})), (std::vector<uint8_t>{0x14, 0xDE, 0xAD, 0xBE, 0xEF, 0x10}));
}

TEST(Bootloader, RefusesTheBootSectionTheRecordPageAndWritesOutsideProgrammingMode) {
    BootBoard b;
    const uint32_t boot = b.board.sim().boot_address();
    const auto boot_before = b.flash(boot, 1024);
    const std::string page(64, char(0x55));
    // not in programming mode yet: refused
    b.exchange(cmd({0x55, 0x00, 0x00, 0x20}));
    EXPECT_EQ(b.exchange(cmd({0x64, 0x00, 0x40, 'F'}) + page + " "), (std::vector<uint8_t>{0x14, 0x11}));
    EXPECT_EQ(b.flash(0, 2), (std::vector<uint8_t>{0xFF, 0xFF}));
    b.exchange(cmd({0x50, 0x20}));
    for (uint32_t byte_addr : {boot, boot + 64, boot - 64 /* the record page */, uint32_t(0x42) /* not page-aligned */}) {
        const uint32_t w = byte_addr / 2;
        b.exchange(cmd({0x55, int(w & 0xFF), int(w >> 8), 0x20}));
        EXPECT_EQ(b.exchange(cmd({0x64, 0x00, 0x40, 'F'}) + page + " "), (std::vector<uint8_t>{0x14, 0x11}))
            << std::hex << byte_addr;
    }
    EXPECT_EQ(b.flash(boot, 1024), boot_before);
}

TEST(Bootloader, RandomBytesWriteNothing) {
    BootBoard b;
    const auto before = b.flash(0, 8192);
    std::mt19937 rng(20261213);
    std::string noise;
    for (int i = 0; i < 3000; ++i) {
        uint8_t v = uint8_t(rng());
        if (v == 0x50) v = 0x51;  // never enter programming mode by chance (needs 'P' + EOP)
        noise.push_back(char(v));
    }
    b.exchange(noise, 1.0);
    EXPECT_EQ(b.flash(0, 8192), before);
    // and it resynchronises the way avrdude does it: syncs until one is answered (the noise may have
    // ended inside a command that still waits for its bytes, up to a 64-byte page)
    bool in_sync = false;
    for (int attempt = 0; attempt < 100 && !in_sync; ++attempt)
        in_sync = b.exchange(cmd({0x30, 0x20}), 0.01) == std::vector<uint8_t>{0x14, 0x10};
    EXPECT_TRUE(in_sync);
}

// ---- The product: psboot and the application on the ATmega88, driven like avrdude (stk500_client.hpp) ----

namespace {

constexpr uint16_t kPage = 64;  // the ATmega88 (the product)

struct ProductBoard {
    pssim::Board board;
    stk::Client client{board};
    std::vector<std::string> lines;
    explicit ProductBoard(const std::string& application)
        : board(pssim::BoardOptions{application, BOOT_HEX, "", false, ""}) {
        board.uart().on_line([this](double, const std::string& l) { lines.push_back(l); });
        board.start();
    }
    // The application's greeting seen within `seconds` (from now).
    bool app_starts_within(double seconds) {
        lines.clear();
        const double end = board.sim().time() + seconds;
        while (board.sim().time() < end) {
            board.sim().run_for(0.01);
            for (const auto& l : lines)
                if (l.find("pscontrol") != std::string::npos && l.find("ready") != std::string::npos) return true;
        }
        return false;
    }
    std::string ask(const std::string& command) {
        lines.clear();
        board.uart().send_line(command, board.sim().time());
        for (int i = 0; i < 200 && lines.empty(); ++i) board.sim().run_for(0.001);
        return lines.empty() ? "" : lines.front();
    }
    std::vector<uint8_t> flash(uint32_t from, uint32_t n) {
        const uint8_t* f = board.sim().avr()->flash;
        return std::vector<uint8_t>(f + from, f + from + n);
    }
    bool resident() { return client.in_sync_ok({0x30, 0x20}); }
    bool upload(const std::vector<uint8_t>& image) {
        return client.begin() && client.write_flash(image, kPage) && client.end();
    }
    // Stops the client between a page's erase and its write: right after `out SPMCSR` with PGWRT|SPMEN,
    // before the `spm` (simavr completes SPM at once, so this is the inside of the write). page < 0:
    // the first page write, whichever page.
    void stop_inside_page_write(int32_t page) {
        cut = false;
        board.sim().set_instruction_hook([this, page](uint32_t, uint64_t) {
            const avr_t* avr = board.sim().avr();
            const uint8_t spmcsr = avr->data[0x57];
            const uint16_t z = uint16_t(avr->data[30] | avr->data[31] << 8);
            if (!cut && spmcsr == 0x05 && previous_spmcsr != 0x05 && (page < 0 || z == page)) {
                cut = true;
                client.stop();
            }
            previous_spmcsr = spmcsr;
        });
    }
    void cut_power() {
        board.sim().set_instruction_hook(nullptr);
        client.resume();
        board.power_cycle();
    }
    bool cut = false;
    uint8_t previous_spmcsr = 0;
};

}  // namespace

TEST(Bootloader, UploadsVerifiesAndStartsTheApplication) {
    ProductBoard b("");
    const auto image = stk::read_hex(APP_HEX);
    ASSERT_TRUE(b.client.begin());
    ASSERT_TRUE(b.client.write_flash(image, kPage));
    ASSERT_TRUE(b.client.verify_flash(image, kPage));
    ASSERT_TRUE(b.client.end());
    EXPECT_TRUE(b.app_starts_within(0.2));
    EXPECT_EQ(b.flash(0, uint32_t(image.size())), image);
    // the application got the reset cause through the hand-over, and logged the upgrade
    // (docs/protocol.md: reset=1 power-on, the last field; event lines "ev SEQ SAMPLE KIND ARG", kind 17
    // upgraded)
    const std::string st = b.ask("status");
    ASSERT_NE(st.rfind(" reset="), std::string::npos) << st;
    EXPECT_EQ(st.substr(st.rfind(" reset=")), " reset=1") << st;
    b.ask("events");
    b.board.sim().run_for(0.2);
    bool upgraded = false;
    for (const auto& l : b.lines) {
        unsigned seq, n, kind, arg;
        upgraded |= std::sscanf(l.c_str(), "ev %u %u %u %u", &seq, &n, &kind, &arg) == 4 && kind == 17;
    }
    EXPECT_TRUE(upgraded);
}

TEST(Bootloader, EntryRules) {
    ProductBoard b(APP_HEX);  // programmed by ISP together with the bootloader: no record
    // power-on: listens about 1 s, then the application
    EXPECT_FALSE(b.app_starts_within(0.9));
    EXPECT_TRUE(b.app_starts_within(0.3));
    b.ask("boot");  // `boot`: the bootloader listens ~8 s (it answers syncs), then the application again
    b.board.sim().run_for(0.1);
    EXPECT_TRUE(b.resident());
    EXPECT_TRUE(b.app_starts_within(9.0));
    EXPECT_NE(b.ask("status").find("reset=16"), std::string::npos);  // bootloader (EventKind::bootloader)
    // avrdude's sync at the start of a line: the application resets into the bootloader
    b.board.uart().send("0 ", b.board.sim().time());
    b.board.sim().run_for(0.1);
    EXPECT_TRUE(b.resident());
}

TEST(Bootloader, AWatchdogResetStartsTheApplicationAtOnce) {
    ProductBoard b(APP_HEX);
    ASSERT_TRUE(b.app_starts_within(1.5));
    b.board.sim().avr()->data[0x54] = 0;
    b.board.uart().send_line("set algo ps", b.board.sim().time());  // any traffic; then stop the watchdog food
    b.board.sim().run_for(0.05);
    // a real watchdog reset: MCUSR = WDRF, no hand-over marker
    avr_reset(b.board.sim().avr());
    b.board.sim().avr()->data[0x54] = 0x08;
    b.board.sim().avr()->pc = b.board.sim().boot_address();
    EXPECT_TRUE(b.app_starts_within(0.05));
    EXPECT_NE(b.ask("status").find("reset=4"), std::string::npos);  // watchdog
}

TEST(Bootloader, LineDroppedMidUploadLeavesTheBootloaderResident) {
    ProductBoard b(APP_HEX);
    const auto image = stk::read_hex(APP_HEX);
    ASSERT_TRUE(b.client.begin());
    for (uint32_t a = 0; a < 20 * kPage; a += kPage) ASSERT_TRUE(b.client.program_page('F', a, image.data() + a, kPage));
    // the client is gone: the listening times out, and the half-written application never starts
    EXPECT_FALSE(b.app_starts_within(3.0));
    b.board.power_cycle();
    EXPECT_FALSE(b.app_starts_within(3.0));
    EXPECT_TRUE(b.resident());
    // a new upload succeeds and starts
    ASSERT_TRUE(b.upload(image));
    EXPECT_TRUE(b.app_starts_within(0.2));
}

TEST(Bootloader, PowerCutInsideAPageWriteNeverStartsAPartialApplication) {
    ProductBoard b(APP_HEX);
    const auto image = stk::read_hex(APP_HEX);
    const uint32_t cut_page = 7 * kPage;
    b.stop_inside_page_write(int32_t(cut_page));
    ASSERT_TRUE(b.client.begin());
    b.client.write_flash(image, kPage);
    ASSERT_TRUE(b.cut);
    EXPECT_EQ(b.flash(cut_page, kPage), std::vector<uint8_t>(kPage, 0xFF));  // erased, not yet written
    b.cut_power();
    EXPECT_FALSE(b.app_starts_within(3.0));
    EXPECT_TRUE(b.resident());
    ASSERT_TRUE(b.upload(image));
    EXPECT_TRUE(b.app_starts_within(0.2));
    EXPECT_EQ(b.flash(0, uint32_t(image.size())), image);
}

TEST(Bootloader, AFlippedBitInTheApplicationKeepsTheBootloaderResident) {
    ProductBoard b("");
    const auto image = stk::read_hex(APP_HEX);
    ASSERT_TRUE(b.upload(image));
    ASSERT_TRUE(b.app_starts_within(0.2));
    // the same flash after a power cycle starts (after the 1 s listening) ...
    b.board.power_cycle();
    EXPECT_TRUE(b.app_starts_within(1.5));
    // ... one flipped bit anywhere in what was written does not
    b.board.sim().avr()->flash[image.size() / 2 + 1] ^= 0x10;
    b.board.power_cycle();
    EXPECT_FALSE(b.app_starts_within(3.0));
    EXPECT_TRUE(b.resident());
}

TEST(Bootloader, EepromSessionFromTheRunningApplicationRestartsItAtOnce) {
    ProductBoard b(APP_HEX);
    ASSERT_TRUE(b.app_starts_within(1.5));
    b.ask("boot");
    b.board.sim().run_for(0.2);
    ASSERT_TRUE(b.client.begin());
    const uint8_t bytes[4] = {0xDE, 0xAD, 0xBE, 0xEF};
    ASSERT_TRUE(b.client.program_page('E', 0x1F0, bytes, 4));
    std::vector<uint8_t> back;
    ASSERT_TRUE(b.client.read('E', 0x1F0, 4, back));
    EXPECT_EQ(back, std::vector<uint8_t>(bytes, bytes + 4));
    ASSERT_TRUE(b.client.end());
    EXPECT_TRUE(b.app_starts_within(0.1));  // not after the 8 s listening
}

TEST(Bootloader, PowerCutAtTheFirstPageOfASecondUploadNeverStartsAPartialApplication) {
    // The first upload breaks off (the record says "in progress", half the application is new). The
    // second one is cut at its first page write, whichever page psboot writes first. If that were the
    // record page (erased, not yet written), the first-word rule would start the half-written
    // application: psboot must not rewrite a record that already says "in progress".
    ProductBoard b(APP_HEX);
    const auto image = stk::read_hex(APP_HEX);
    // a different "application", so that half of each is a mix (built element by element: GCC 12 at -O3
    // reports a copy-then-modify of the vector as -Wfree-nonheap-object, a known false positive)
    std::vector<uint8_t> other;
    other.reserve(image.size());
    for (const uint8_t v : image) other.push_back(static_cast<uint8_t>(v ^ 0x5A));
    ASSERT_TRUE(b.client.begin());
    for (uint32_t a = 0; a < 30 * kPage; a += kPage) ASSERT_TRUE(b.client.program_page('F', a, other.data() + a, kPage));
    b.board.power_cycle();
    ASSERT_FALSE(b.app_starts_within(2.0));
    b.stop_inside_page_write(-1);
    ASSERT_TRUE(b.client.begin());
    b.client.program_page('F', 0, image.data(), kPage);
    ASSERT_TRUE(b.cut);
    b.cut_power();
    EXPECT_FALSE(b.app_starts_within(3.0));
    EXPECT_TRUE(b.resident());
}

// ---- The image descriptor (boot_format.h): an upload that is not the image the build described ----

namespace {

// BOOT_DESCRIPTOR_ADDR: after the application's own table of 22 vectors (0..ADC, app_startup.S), of 2
// bytes (ATmega88, the product), of 4 (ATmega168). ImagesCarryAStampedDescriptor checks the ATmega88
// number against the built image.
constexpr uint32_t kDescriptor88 = 22 * 2;

uint16_t crc16(uint16_t crc, const uint8_t* p, size_t n) {  // CRC-16/CCITT-FALSE, written out again here
    for (size_t i = 0; i < n; ++i)
        for (int b = 7; b >= 0; --b) {
            const bool top = ((crc >> 15) ^ (p[i] >> b)) & 1;
            crc = uint16_t(crc << 1);
            if (top) crc ^= 0x1021;
        }
    return crc;
}
uint16_t word(const std::vector<uint8_t>& v, uint32_t at) { return uint16_t(v[at] | v[at + 1] << 8); }
// The descriptor's CRC: [0, length) without its own two bytes
uint16_t descriptor_crc(const std::vector<uint8_t>& image, uint32_t descriptor) {
    const uint32_t c = descriptor + BOOT_DESCRIPTOR_CRC;
    return crc16(crc16(0xFFFF, image.data(), c), image.data() + c + 2, image.size() - c - 2);
}

// What `head -400 pscontrol.hex` keeps: 400 data records of 16 bytes from address 0, no EOF record.
std::vector<uint8_t> head_400(std::vector<uint8_t> image) {
    image.resize(400 * 16);
    return image;
}

// The record's magic word after an upload (ProductBoard: the page under the boot section)
uint16_t record_magic(ProductBoard& b) { return word(b.flash(b.board.sim().boot_address() - kPage, 2), 0); }

// Uploads like avrdude: sync, pages (all but `skip`), verify what was written, leave. The result of
// leave: psboot answers FAILED when it refuses to mark the upload valid.
bool upload_leave(ProductBoard& b, const std::vector<uint8_t>& image, int32_t skip = -1) {
    EXPECT_TRUE(b.client.begin());
    for (uint32_t a = 0; a < image.size(); a += kPage) {
        if (int32_t(a) == skip) continue;
        const uint16_t n = uint16_t(std::min<size_t>(kPage, image.size() - a));
        EXPECT_TRUE(b.client.program_page('F', a, image.data() + a, n));
        std::vector<uint8_t> back;
        EXPECT_TRUE(b.client.read('F', a, n, back));
        EXPECT_TRUE(std::equal(back.begin(), back.end(), image.begin() + a));  // avrdude's verify passes
    }
    return b.client.end();
}

}  // namespace

TEST(Bootloader, ImagesCarryAStampedDescriptor) {
    // the .hex that avrdude uploads (made from the ELF after psstamp) carries the stamped values
    for (const char* hex : {APP_HEX, APP_TEST_HEX}) {
        const auto image = stk::read_hex(hex);
        ASSERT_GT(image.size(), kDescriptor88 + BOOT_DESCRIPTOR_BYTES) << hex;
        EXPECT_EQ(word(image, kDescriptor88) | uint32_t(word(image, kDescriptor88 + 2)) << 16,
                  uint32_t(BOOT_DESCRIPTOR_MAGIC)) << hex;
        EXPECT_EQ(word(image, kDescriptor88 + BOOT_DESCRIPTOR_LENGTH), image.size()) << hex;
        EXPECT_EQ(word(image, kDescriptor88 + BOOT_DESCRIPTOR_CRC), descriptor_crc(image, kDescriptor88)) << hex;
    }
}

TEST(Bootloader, ATruncatedImageStaysInTheBootloader) {
    // Issue 12, item 9: `head -400 pscontrol.hex` wrote and verified, was recorded valid, and the
    // half-written application was started.
    ProductBoard b("");
    const auto part = head_400(stk::read_hex(APP_HEX));
    EXPECT_FALSE(upload_leave(b, part));
    EXPECT_EQ(record_magic(b), BOOT_RECORD_IN_PROGRESS);
    EXPECT_TRUE(b.resident());  // listening at once, not started
    b.board.power_cycle();
    EXPECT_FALSE(b.app_starts_within(3.0));
    EXPECT_TRUE(b.resident());
    // the whole image afterwards is accepted and starts
    EXPECT_TRUE(upload_leave(b, stk::read_hex(APP_HEX)));
    EXPECT_EQ(record_magic(b), BOOT_RECORD_VALID);
    EXPECT_TRUE(b.app_starts_within(0.2));
}

TEST(Bootloader, ATruncatedImageOverAnOlderApplicationStaysInTheBootloader) {
    // the flash after the cut still holds the old application's tail: a mix that must not start
    ProductBoard b(APP_HEX);
    ASSERT_TRUE(b.app_starts_within(1.5));
    std::vector<uint8_t> newer = stk::read_hex(APP_TEST_HEX);  // a different build, its own descriptor
    b.ask("boot");
    b.board.sim().run_for(0.2);
    EXPECT_FALSE(upload_leave(b, head_400(newer)));
    EXPECT_TRUE(b.resident());
    b.board.power_cycle();
    EXPECT_FALSE(b.app_starts_within(3.0));
}

TEST(Bootloader, APaddedImageStaysInTheBootloader) {
    // the test twin (no panel): the product image leaves only 8 B below the record's page
    const auto image = stk::read_hex(APP_TEST_HEX);
    // the first padding stays inside the image's last page (whatever the image's length; a page-aligned
    // image gets 40 bytes in a fresh page), the second runs over into the next page(s), up to the end of
    // the application area (the validity record's page below the boot section)
    const size_t room = kPage - image.size() % kPage;
    const size_t area = ProductBoard("").board.sim().boot_address() - kPage;
    const size_t beyond = std::min<size_t>(300, area - image.size());
    ASSERT_GT(beyond, room) << "the image leaves no page to pad into";
    for (size_t pad : {std::min<size_t>(40, room), beyond}) {
        ProductBoard b("");
        auto padded = image;
        padded.resize(image.size() + pad, 0x00);  // e.g. objcopy --pad-to (gap fill 0)
        EXPECT_FALSE(upload_leave(b, padded)) << pad;
        EXPECT_TRUE(b.resident()) << pad;
        b.board.power_cycle();
        EXPECT_FALSE(b.app_starts_within(3.0)) << pad;
    }
    // 0xFF after the image is what erased flash holds (and what avrdude fills a last page with): accepted
    ProductBoard b("");
    auto erased = image;
    erased.resize(image.size() + beyond, 0xFF);
    EXPECT_TRUE(upload_leave(b, erased));
    EXPECT_TRUE(b.app_starts_within(0.2));
}

TEST(Bootloader, AnImageWithAPageMissingStaysInTheBootloader) {
    // a hole in the .hex: avrdude skips the page, the flash keeps what it held (erased here)
    ProductBoard b("");
    const auto image = stk::read_hex(APP_HEX);
    const int32_t hole = 50 * kPage;
    EXPECT_FALSE(upload_leave(b, image, hole));
    EXPECT_EQ(record_magic(b), BOOT_RECORD_IN_PROGRESS);
    EXPECT_TRUE(b.resident());
    b.board.power_cycle();
    EXPECT_FALSE(b.app_starts_within(3.0));
}

TEST(Bootloader, AnImageWithAPageMissingOverAnotherApplicationStaysInTheBootloader) {
    // the skipped page keeps the other application's bytes there
    ProductBoard b(APP_TEST_HEX);
    const auto image = stk::read_hex(APP_HEX), other = stk::read_hex(APP_TEST_HEX);
    const uint32_t hole = 50 * kPage;
    ASSERT_FALSE(std::equal(image.begin() + hole, image.begin() + hole + kPage, other.begin() + hole));
    ASSERT_TRUE(b.app_starts_within(1.5));
    b.ask("boot");
    b.board.sim().run_for(0.2);
    EXPECT_FALSE(upload_leave(b, image, int32_t(hole)));
    EXPECT_TRUE(b.resident());
    b.board.power_cycle();
    EXPECT_FALSE(b.app_starts_within(3.0));
}

TEST(Bootloader, AForeignApplicationWithoutADescriptorStillRuns) {
    // a student's own program: no magic at the descriptor address, today's rule (CRC of what was written)
    ProductBoard b("");
    auto foreign = stk::read_hex(APP_TEST_HEX);  // (the product image has no room for the 40 B below)
    std::fill(foreign.begin() + kDescriptor88, foreign.begin() + kDescriptor88 + BOOT_DESCRIPTOR_BYTES, 0xFF);
    foreign.resize(foreign.size() + 40, 0x00);  // and a length no descriptor would accept
    EXPECT_TRUE(upload_leave(b, foreign));
    EXPECT_EQ(record_magic(b), BOOT_RECORD_VALID);
    EXPECT_TRUE(b.app_starts_within(0.2));
    b.board.power_cycle();
    EXPECT_TRUE(b.app_starts_within(1.5));
}

TEST(Bootloader, ATMEGA88ChecksItsDescriptorAndRunsAForeignProgram) {
    // The descriptor's place and psboot's check follow the device (here 0x2C, 64-byte pages). A made-up
    // image with a descriptor: truncated and holed refused, whole accepted. Then the harness probe, a
    // program without one, uploads and runs.
    constexpr uint16_t page = 64;
    std::vector<uint8_t> image(1000);
    for (size_t i = 0; i < image.size(); ++i) image[i] = uint8_t(i * 13 + 7);
    const uint32_t d = kDescriptor88;
    const uint32_t magic = BOOT_DESCRIPTOR_MAGIC;
    for (int i = 0; i < 4; ++i) image[d + i] = uint8_t(magic >> (8 * i));
    image[d + BOOT_DESCRIPTOR_LENGTH] = uint8_t(image.size());
    image[d + BOOT_DESCRIPTOR_LENGTH + 1] = uint8_t(image.size() >> 8);
    const uint16_t crc = descriptor_crc(image, d);
    image[d + BOOT_DESCRIPTOR_CRC] = uint8_t(crc);
    image[d + BOOT_DESCRIPTOR_CRC + 1] = uint8_t(crc >> 8);

    BootBoard b;
    stk::Client client(b.board);
    const uint32_t record = b.board.sim().boot_address() - page;
    auto upload = [&](const std::vector<uint8_t>& img, int32_t skip) {
        EXPECT_TRUE(client.begin());
        for (uint32_t a = 0; a < img.size(); a += page) {
            if (int32_t(a) == skip) continue;
            EXPECT_TRUE(client.program_page('F', a, img.data() + a, uint16_t(std::min<size_t>(page, img.size() - a))));
        }
        return client.end();
    };
    EXPECT_FALSE(upload(image, 5 * page));  // first: later uploads would fill the hole
    EXPECT_EQ(word(b.flash(record, 2), 0), BOOT_RECORD_IN_PROGRESS);
    EXPECT_FALSE(upload(std::vector<uint8_t>(image.begin(), image.begin() + 600), -1));
    EXPECT_EQ(word(b.flash(record, 2), 0), BOOT_RECORD_IN_PROGRESS);
    EXPECT_TRUE(upload(image, -1));
    EXPECT_EQ(word(b.flash(record, 2), 0), BOOT_RECORD_VALID);

    BootBoard p;  // fresh
    stk::Client probe_client(p.board);
    const auto probe = stk::read_hex(PROBE_HEX);
    ASSERT_TRUE(probe_client.begin());
    ASSERT_TRUE(probe_client.write_flash(probe, page));
    p.rx.clear();
    ASSERT_TRUE(probe_client.end());
    p.board.sim().run_for(0.2);
    EXPECT_NE(std::string(p.rx.begin(), p.rx.end()).find("boot mcusr="), std::string::npos);
}
