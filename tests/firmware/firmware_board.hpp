// The application firmware on the simulated board, for tests: send a command, get its reply.
#pragma once
#include <cmath>
#include <string>
#include <vector>

#include "psdesign/closed_loop.hpp"
#include "pssim/board.hpp"
#include "pssim/runner.hpp"
#include "pssim/scenario.hpp"

namespace fwtest {

struct FirmwareBoard {
    pssim::Board board;
    std::vector<std::string> replies;  // lines starting with ok / err
    std::vector<std::string> lines;    // everything
    // With a bootloader the board starts in it (1 s listening, then the application).
    explicit FirmwareBoard(const std::string& eeprom = "", const char* image = FW_IMAGE, const char* boot = "",
                           const char* mcu = FW_MCU)
        : board(pssim::BoardOptions{image, boot, eeprom, false, mcu}) {
        board.uart().on_line([this](double, const std::string& l) {
            lines.push_back(l);
            if (l.rfind("ok", 0) == 0 || l.rfind("err", 0) == 0) replies.push_back(l);
        });
        board.start();
        wait_reply(*boot ? 1.5 : 0.3);  // "ok pscontrol ... ready"
    }
    std::string wait_reply(double timeout) {
        const size_t n = replies.size();
        const double end = board.sim().time() + timeout;
        while (replies.size() == n && board.sim().time() < end)
            if (!board.sim().run_for(0.001)) break;
        return replies.size() > n ? replies.back() : "(no reply)";
    }
    std::string ask(const std::string& cmd, double timeout = 0.5) {
        board.uart().send_line(cmd, board.sim().time());
        return wait_reply(timeout);
    }
    void run_until(double t) { board.sim().run_until(t); }
    // The "ev ..." lines of an `events` listing, oldest first.
    std::vector<std::string> event_lines() {
        const size_t from = lines.size();
        ask("events");
        run_until(board.sim().time() + 0.5);
        std::vector<std::string> out;
        for (size_t i = from; i < lines.size(); ++i)
            if (lines[i].rfind("ev ", 0) == 0) out.push_back(lines[i]);
        return out;
    }
};

// Issue 13's RAM budget, measured on the image in the simulated core: static RAM (.data + .bss + .noinit
// from the start of SRAM) <= 768 B, and >= 64 B never touched by the stack (the SRAM paint's high-water
// mark above the end of .bss).
inline void expect_ram_budget(pssim::Board& b, const std::string& after) {
    const pssim::StackReport r = b.sim().stack_report();
    EXPECT_FALSE(r.overflowed) << after;
    EXPECT_LE(int(r.bss_end) - int(b.sim().device().sram_start), 768) << after;
    EXPECT_GE(r.free_bytes(), 64) << after << ": high-water mark 0x" << std::hex << r.high_water
                                  << ", end of .bss 0x" << r.bss_end;
}

}  // namespace fwtest
