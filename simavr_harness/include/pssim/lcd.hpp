// The MiniMEXLE's 2 x 16 character LCD: simavr 1.6's hd44780 part (libsimavrparts) wired as on the board
// (avr/board/board_map.hpp): D4..D7 = PC0..PC3, RS = PD4, E = PD7, R/W tied low (4-bit, write only).
//
// What the harness adds around the part (docs/simulation.md, "The LCD and the buttons"):
//  - data latched as E falls, as on the chip (the part samples 1 cycle after E rises);
//  - the real chip's power-on state (8-bit interface, increment); the part starts in 4-bit mode;
//  - the datasheet's execution times checked (the part accepts a byte at any time): a write less than
//    37 us after the previous one (1.52 ms after clear or home), or less than 15 ms after power-on, is
//    a fault; so are CGRAM (custom characters: the part overflows its memory) and display shift
//    (the part ignores it);
//  - its printf chatter on stdout silenced (part_chatter.hpp).
// The LCD is powered with the board: Board::power_cycle() resets it too, a watchdog or external reset
// of the AVR does not.
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace pssim {

class Simulator;

class Lcd {
public:
    using ChangeFn = std::function<void(double t_s, const std::string& l0, const std::string& l1)>;

    explicit Lcd(Simulator& sim);
    ~Lcd();
    Lcd(const Lcd&) = delete;
    Lcd& operator=(const Lcd&) = delete;

    // The 16 characters of DDRAM a row shows (row 0: addresses 0x00..0x0F, row 1: 0x40..0x4F), as the
    // character codes the firmware wrote (the HD44780 ROM A00: ASCII 0x20..0x7D; 0x5C is a yen sign).
    std::string line(int row) const;
    std::string text() const { return line(0) + "\n" + line(1); }
    bool display_on() const;  // the D bit of "display on/off control"; off after power-on

    // Called when the text has changed and the firmware then wrote nothing for settle_s simulated
    // seconds (one call per screen update, however it is spread over the main loop), with the time of
    // the update's last write. settle 0: a call for every write that changes the text.
    void on_change(ChangeFn fn) { listeners_.push_back(std::move(fn)); }
    void set_settle(double settle_s) { settle_s_ = settle_s; }
    // Reports a change still waiting for its settle time (at the end of a run).
    void flush();

    // The screen as a PNG: the 5 x 8 dot cells in a green-backlight look, 4 px per dot.
    void write_png(const std::string& path) const;

    // Datasheet timing the firmware broke and features the part does not model, one message each
    // (with the simulated time); empty for a well-behaved firmware.
    const std::vector<std::string>& faults() const { return faults_; }
    uint64_t bytes_written() const { return bytes_; }

    void power_on();  // the LCD's own power-on reset: blank, 8-bit interface, display off

private:
    struct Part;
    void on_byte(uint8_t byte, bool data);
    void on_enable_fall();
    void changed();
    void check_settled();
    void fault(const std::string& what);

    Simulator& sim_;
    std::unique_ptr<Part> part_;
    std::vector<ChangeFn> listeners_;
    std::vector<std::string> faults_;
    double settle_s_ = 0.010;
    uint64_t bytes_ = 0;
    uint64_t busy_until_ = 0;     // cycle: the last instruction's execution time ends
    uint64_t powered_at_ = 0;     // cycle of the last power-on
    uint64_t last_write_ = 0;     // cycle of the last write that changed the text
    bool check_armed_ = false;
    std::string reported_;        // the text last reported to the listeners
};

}  // namespace pssim
