// psboot under random STK500v1 frames (issue 16, "random streams in the simulator"): a seeded stream of
// a few thousand frames — every command of the subset with random arguments, wrong lengths, a wrong or
// missing CRC_EOP, plain random bytes — interleaved with valid frames whose answers are checked, and
// one complete valid upload in the middle of it (avrdude's sequence, stk500_client.hpp, with random
// frames between its pages). Invariants:
//   - the boot section is never written;
//   - the application area is untouched (erased) before the upload, holds exactly the uploaded image
//     after it, and stays so through the frames that follow; the record page changes only by the upload;
//   - the uploaded application starts, and starts again after a power cycle.
// Programming mode (0x50 CRC_EOP) is entered only by the valid upload: the random stream never holds
// that pair, so no other frame may write (docs/bootloader.md: writes need programming mode). Inside the
// upload the random frames are whole (their declared lengths) and never a valid flash page write to the
// application area: such a frame is an upload, not noise.
#include <gtest/gtest.h>

#include <simavr/sim_avr.h>

#include <algorithm>
#include <random>
#include <string>
#include <vector>

#include "pssim/board.hpp"
#include "stk500_client.hpp"

namespace {

constexpr uint32_t kSeed = 16;
constexpr uint16_t kPage = 64;  // the ATmega88
constexpr uint8_t kEop = 0x20, kEnterProgmode = 0x50;

using Bytes = std::vector<uint8_t>;

int draw(std::mt19937& r, int lo, int hi) { return lo + int(r() % uint32_t(hi - lo + 1)); }

// The subset psboot answers, with the number of argument bytes before CRC_EOP (0x64: 3 + its length).
struct Cmd {
    uint8_t code;
    int args;
};
const Cmd kCommands[] = {{0x30, 0}, {0x41, 1}, {0x42, 20}, {0x45, 5}, {0x51, 0}, {0x52, 0}, {0x55, 2},
                         {0x56, 4}, {0x64, 3}, {0x74, 3}, {0x75, 0}};

struct Stream {
    pssim::Board board{pssim::BoardOptions{"", BOOT_HEX, "", false, ""}};
    stk::Client client{board};
    std::mt19937 rng{kSeed};
    uint32_t boot = 0;
    long frames = 0, valid = 0;
    Bytes last_tame;

    Stream() {
        board.start();
        board.sim().run_for(0.01);
        boot = board.sim().boot_address();
    }
    Bytes flash(uint32_t from, uint32_t n) {
        const uint8_t* f = board.sim().avr()->flash;
        return Bytes(f + from, f + from + n);
    }
    void send(const Bytes& b, double run_s) {
        board.uart().send(std::string(b.begin(), b.end()), board.sim().time());
        board.sim().run_for(run_s + 0.00027 * double(b.size()));
    }
    // Any random frame: a command of the subset or a random byte, a random number of random argument
    // bytes (often the right one), CRC_EOP or not; never the pair "enter programming mode".
    Bytes wild_frame() {
        Bytes f;
        const Cmd c = kCommands[draw(rng, 0, 10)];
        f.push_back(draw(rng, 0, 5) == 0 ? uint8_t(rng()) : c.code);
        int n = draw(rng, 0, 2) ? c.args : draw(rng, 0, 70);
        if (f[0] == 0x64 && n == 3) {  // a page frame: its length, memory type and data
            const int len = draw(rng, 0, 3) ? kPage : draw(rng, 0, 300);
            f.push_back(uint8_t(len >> 8));
            f.push_back(uint8_t(len));
            f.push_back(draw(rng, 0, 2) ? 'F' : draw(rng, 0, 1) ? 'E' : uint8_t(rng()));
            n = len & 0xFF;  // psboot counts the low byte
        }
        for (int i = 0; i < n; ++i) f.push_back(uint8_t(rng()));
        f.push_back(draw(rng, 0, 4) ? kEop : uint8_t(rng()));
        return f;
    }
    // A whole frame of the subset that cannot write the application area: inside an upload.
    Bytes tame_frame() {
        for (;;) {
            const Cmd c = kCommands[draw(rng, 0, 10)];
            if (c.code == 0x51) continue;  // leaving programming mode would end the upload
            Bytes f{c.code};
            if (c.code == 0x64) {
                const int len = draw(rng, 1, kPage);
                const uint8_t mem = draw(rng, 0, 1) ? 'F' : 'E';
                f.insert(f.end(), {0, uint8_t(len), mem});
                for (int i = 0; i < len; ++i) f.push_back(uint8_t(rng()));
                // a flash page with CRC_EOP goes to the boot section, the record page or an unaligned
                // address (load address first); otherwise the EOP is wrong
                if (mem == 'F') {
                    const int where = draw(rng, 0, 3);
                    const uint32_t a = where == 0 ? boot + kPage * uint32_t(draw(rng, 0, 15))
                                       : where == 1 ? boot - kPage
                                       : where == 2 ? uint32_t(draw(rng, 0, int(boot) - 1)) | 1u
                                                    : 0;
                    if (where == 3) {
                        f.push_back(uint8_t(draw(rng, 0x21, 0xFF)));
                        return f;
                    }
                    Bytes load{0x55, uint8_t(a / 2), uint8_t(a / 2 >> 8), kEop};
                    f.insert(f.begin(), load.begin(), load.end());
                }
                f.push_back(kEop);
                return f;
            }
            for (int i = 0; i < c.args; ++i) f.push_back(uint8_t(rng()));
            f.push_back(draw(rng, 0, 3) ? kEop : uint8_t(draw(rng, 0x21, 0xFF)));
            return f;
        }
    }
    // No "enter programming mode" anywhere in the bytes: 0x50 CRC_EOP becomes 0x51 CRC_EOP.
    static void defuse(Bytes& b) {
        for (size_t i = 0; i + 1 < b.size(); ++i)
            if (b[i] == kEnterProgmode && b[i + 1] == kEop) b[i] = 0x51;
    }
    // Syncs until one is answered, as avrdude does (a frame may still wait for up to 255 data bytes);
    // the application, if it runs, resets into psboot at "0 " at the start of a line. A line break first,
    // and again every 20 attempts: one sent while the application was just starting is lost (its UART
    // is not on yet), and its syncs then only lengthen a line that is not at its start (met at frame
    // 2486 of this seed once the panel was in the image).
    bool resync() {
        for (int attempt = 0; attempt < 300; ++attempt) {
            if (attempt % 20 == 0) send({'\n', '0', ' '}, 0.05);
            if (client.transact({0x30, kEop}, 2, 0.005) == Bytes{0x14, 0x10}) {
                drain();  // the answers to the syncs before it
                if (client.transact({0x30, kEop}, 2, 0.05) == Bytes{0x14, 0x10}) return true;
            }
        }
        return false;
    }
    // Runs until nothing has been sent for 10 ms.
    void drain() {
        for (size_t n = ~size_t(0); n != board.uart().transmitted().size();) {
            n = board.uart().transmitted().size();
            board.sim().run_for(0.01);
        }
    }
    // A valid frame whose answer is known: sync, parameters, the signature, a page read of `expected`.
    void valid_frame(const Bytes& expected_flash) {
        ++valid;
        ASSERT_TRUE(resync()) << "frame " << frames;
        switch (draw(rng, 0, 3)) {
            case 0: EXPECT_EQ(client.transact({0x30, kEop}, 2), (Bytes{0x14, 0x10})); break;
            case 1: EXPECT_EQ(client.transact({0x41, 0x81, kEop}, 3), (Bytes{0x14, 0x08, 0x10})); break;
            case 2: EXPECT_EQ(client.transact({0x75, kEop}, 5), (Bytes{0x14, 0x1E, 0x93, 0x0A, 0x10})); break;
            default: {
                const uint32_t a = uint32_t(draw(rng, 0, int(boot) + 1023 - kPage)) & ~1u;  // word addresses
                const uint16_t n = uint16_t(draw(rng, 1, kPage));
                Bytes back;
                ASSERT_TRUE(client.read('F', a, n, back)) << "frame " << frames;
                EXPECT_EQ(back, Bytes(expected_flash.begin() + a, expected_flash.begin() + a + n)) << std::hex << a;
            }
        }
    }
    // `count` wild frames (in bursts), a valid one after each burst; the flash must stay `expected`.
    void wild(int count, const Bytes& expected) {
        for (int i = 0; i < count;) {
            Bytes burst;
            for (int k = draw(rng, 1, 20); k && i < count; --k, ++i) {
                const Bytes f = draw(rng, 0, 9) ? wild_frame() : Bytes(size_t(draw(rng, 1, 30)), uint8_t(rng()));
                burst.insert(burst.end(), f.begin(), f.end());
                ++frames;
            }
            defuse(burst);
            send(burst, 0.01);
            valid_frame(expected);
            ASSERT_EQ(flash(0, boot + 1024), expected) << "after frame " << frames;
        }
    }
};

}  // namespace

TEST(BootRandomFrames, NeverWriteTheBootSectionAndOnlyTheValidUploadLands) {
    Stream s;
    const Bytes erased = s.flash(0, s.boot + 1024);  // psboot alone: the application area erased
    ASSERT_TRUE(std::all_of(erased.begin(), erased.begin() + s.boot, [](uint8_t b) { return b == 0xFF; }));
    const Bytes boot_section(erased.begin() + s.boot, erased.end());

    s.wild(1500, erased);  // before the upload: nothing may change

    // the valid upload, random whole frames between its pages
    const Bytes image = stk::read_hex(APP_HEX);
    ASSERT_LT(image.size(), s.boot - kPage);
    ASSERT_TRUE(s.resync());
    ASSERT_TRUE(s.client.begin());
    for (uint32_t a = 0; a < image.size(); a += kPage) {
        for (int k = draw(s.rng, 0, 4); k; --k) {
            s.last_tame = s.tame_frame();
            s.send(s.last_tame, 0.005);
            ++s.frames;
        }
        ASSERT_TRUE(s.resync());  // the random frames' answers (a page read: 255 bytes) have drained
        ASSERT_TRUE(s.client.program_page('F', a, image.data() + a,
                                          uint16_t(std::min<size_t>(kPage, image.size() - a))))
            << std::hex << a << ": answered " << [&s] {
                   std::string t;
                   for (uint8_t v : s.client.received()) t += std::to_string(v) + " ";
                   return t;
               }() << "after " << std::dec << s.frames << " frames, last " << [&s] {
                   std::string t;
                   for (uint8_t v : s.last_tame) t += std::to_string(v) + " ";
                   return t;
               }();
    }
    ASSERT_TRUE(s.client.verify_flash(image, kPage));
    ASSERT_TRUE(s.client.end());
    s.board.sim().run_for(0.2);
    Bytes expected = s.flash(0, s.boot + 1024);
    EXPECT_EQ(Bytes(expected.begin(), expected.begin() + long(image.size())), image);
    EXPECT_TRUE(std::all_of(expected.begin() + long(image.size()), expected.begin() + (s.boot - kPage),
                            [](uint8_t b) { return b == 0xFF; }));
    EXPECT_EQ(Bytes(expected.begin() + s.boot, expected.end()), boot_section);

    s.wild(1500, expected);  // after it: the image stays, psboot or the application answering

    // and the uploaded application starts after a power cycle (psboot's 1 s listening first)
    std::vector<std::string> lines;
    s.board.uart().on_line([&lines](double, const std::string& l) { lines.push_back(l); });
    s.board.power_cycle();
    s.board.sim().run_for(1.5);
    EXPECT_TRUE(std::any_of(lines.begin(), lines.end(),
                            [](const std::string& l) { return l.find("ok pscontrol ") != std::string::npos; }));  // after psboot's binary answers
    EXPECT_EQ(s.flash(0, s.boot + 1024), expected);
    RecordProperty("frames", int(s.frames));
    RecordProperty("valid_frames", int(s.valid));
}
