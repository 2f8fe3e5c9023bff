#include "pssim/lcd.hpp"

#include <simavr/avr_ioport.h>
#include <simavr/sim_avr.h>
#include <simavr/sim_irq.h>
extern "C" {  // the parts' headers have no extern "C" of their own
#include <simavr/parts/hd44780.h>
}

#include <array>
#include <cstdio>
#include <cstring>

#include "../../avr/board/board_map.hpp"
#include "part_chatter.hpp"
#include "pssim/simulator.hpp"

namespace pssim {

namespace {

constexpr double kPowerOnWait_s = 0.015;  // datasheet: > 15 ms after VCC reaches 4.5 V
constexpr uint32_t kShortExec_us = 37, kLongExec_us = 1520;  // most instructions / clear and home
constexpr uint32_t kInitExec_us[] = {4100, 100};  // after the 1st and 2nd "function set 8-bit"
constexpr size_t kMaxFaults = 20;
constexpr uint16_t kScratch = 0x80;  // 16 bytes of the part's memory after DDRAM that no row shows

}  // namespace

// A port pin wired to one of the part's inputs (value & 1: some simavr IRQs carry flags above bit 0).
struct Wire {
    Lcd* lcd;
    avr_irq_t* to;
    bool enable;
    uint32_t level = 0;  // E: the AVR's level
};

struct Lcd::Part {
    hd44780_t hd;
    std::array<Wire, 6> wires;  // D4..D7, RS, E
    int init_step = 0;          // "function set 8-bit" commands since power-on
    uint16_t address = 0;       // the address the next data byte goes to
    bool cgram = false;         // after "set CGRAM address", until a DDRAM address, clear or home

    static void forward(avr_irq_t*, uint32_t v, void* param) {
        auto* w = static_cast<Wire*>(param);
        const uint32_t level = v & 1;
        if (!w->enable) return avr_raise_irq(w->to, level);
        // The chip latches D4..D7 and RS as E falls; the part samples them 1 cycle after E rises.
        // So the part sees E as a short pulse at the AVR's falling edge: it then samples the lines as
        // they were when E fell (its 1-cycle timer runs before the AVR's next instruction).
        if (level == w->level) return;
        w->level = level;
        if (level) return;
        w->lcd->on_enable_fall();
        avr_raise_irq(w->to, 1);
        avr_raise_irq(w->to, 0);
    }
    // The part raises BUSY after it has executed a whole byte (both nibbles in 4-bit mode).
    static void busy(avr_irq_t*, uint32_t v, void* param) {
        auto* lcd = static_cast<Lcd*>(param);
        const hd44780_t& hd = lcd->part_->hd;
        if (v & 1) lcd->on_byte(hd.datapins, hd.pinstate & (1u << IRQ_HD44780_RS));
    }
};

Lcd::Lcd(Simulator& sim) : sim_(sim), part_(std::make_unique<Part>()) {
    silence_part_chatter();
    avr_t* avr = sim.avr();
    hd44780_init(avr, &part_->hd, board::kLcdColumns, board::kLcdRows);
    avr_irq_t* in = part_->hd.irq;
    const auto pin = [avr](char port, int bit) { return avr_io_getirq(avr, AVR_IOCTL_IOPORT_GETIRQ(port), bit); };
    for (int i = 0; i < 4; ++i) part_->wires[i] = {this, in + IRQ_HD44780_D4 + i, false};
    part_->wires[4] = {this, in + IRQ_HD44780_RS, false};
    part_->wires[5] = {this, in + IRQ_HD44780_E, true};
    for (int i = 0; i < 4; ++i)
        avr_irq_register_notify(pin('C', board::kLcdDataPortCShift + i), Part::forward, &part_->wires[i]);
    avr_irq_register_notify(pin('D', board::kLcdRsPortDBit), Part::forward, &part_->wires[4]);
    avr_irq_register_notify(pin('D', board::kLcdEPortDBit), Part::forward, &part_->wires[5]);
    avr_raise_irq(in + IRQ_HD44780_RW, 0);  // R/W tied to ground
    avr_irq_register_notify(in + IRQ_HD44780_BUSY, Part::busy, this);
    static_assert(board::kLcdDataPortCMask == (0x0F << board::kLcdDataPortCShift), "D4..D7: 4 adjacent PORTC bits");
    power_on();
    reported_ = text();  // the blank screen is no change
}

Lcd::~Lcd() = default;

void Lcd::power_on() {
    hd44780_t& hd = part_->hd;
    std::memset(hd.vram, ' ', sizeof hd.vram);
    hd.cursor = 0;
    hd.datapins = 0;
    // the chip's internal reset: 8-bit interface, 1 line, display off, increment (the part: all zero,
    // which is 4-bit and decrement)
    hd.flags = uint16_t((1u << HD44780_FLAG_D_L) | (1u << HD44780_FLAG_I_D));
    part_->init_step = 0;
    part_->address = 0;
    part_->cgram = false;
    powered_at_ = sim_.cycles();
    busy_until_ = 0;
    changed();
}

std::string Lcd::line(int row) const {
    if (row < 0 || row >= board::kLcdRows) return std::string();
    return std::string(reinterpret_cast<const char*>(part_->hd.vram) + (row ? 0x40 : 0x00), board::kLcdColumns);
}

bool Lcd::display_on() const { return hd44780_get_flag(const_cast<hd44780_t*>(&part_->hd), HD44780_FLAG_D); }

void Lcd::fault(const std::string& what) {
    if (faults_.size() < kMaxFaults) {
        char t[32];
        std::snprintf(t, sizeof t, "t=%.6f s: ", sim_.time());
        faults_.push_back(t + what + (faults_.size() + 1 == kMaxFaults ? " (further faults not listed)" : ""));
    }
}

// Every nibble (latched as E falls) must come after the previous instruction's execution time.
void Lcd::on_enable_fall() {
    const uint64_t now = sim_.cycles();
    if (now < powered_at_ + sim_.seconds_to_cycles(kPowerOnWait_s))
        fault("LCD written less than 15 ms after power-on");
    else if (now < busy_until_)
        fault("LCD written while busy: " + std::to_string((busy_until_ - now) * 1000000 / sim_.frequency()) +
              " us before the previous instruction's execution time ends");
}

// The chip's address counter after a DDRAM access at `a` (the part's 1.6 counter runs on linearly
// from 0x27 into memory no row shows, and stops at 0 counting down).
uint16_t next_ddram_address(uint16_t a, bool increment, bool two_lines) {
    if (two_lines) {
        if (increment) return a == 0x27 ? 0x40 : a == 0x67 ? 0x00 : uint16_t(a + 1);
        return a == 0x40 ? 0x27 : a == 0x00 ? 0x67 : uint16_t(a - 1);
    }
    if (increment) return a == 0x4F ? 0x00 : uint16_t(a + 1);
    return a == 0x00 ? 0x4F : uint16_t(a - 1);
}

// Called after the part has executed a byte: its address counter put right, faults noted.
void Lcd::on_byte(uint8_t byte, bool data) {
    ++bytes_;
    hd44780_t& hd = part_->hd;
    uint32_t exec_us = kShortExec_us;
    if (data && part_->cgram) {
        if (hd.cursor >= kScratch + 16) hd.cursor = kScratch;
    } else if (data) {
        hd.cursor = next_ddram_address(part_->address, hd44780_get_flag(&hd, HD44780_FLAG_I_D),
                                       hd44780_get_flag(&hd, HD44780_FLAG_N));
        changed();
    } else if (byte & 0x80) {  // set DDRAM address
        part_->cgram = false;
    } else if (byte & 0x40) {
        fault("CGRAM (custom characters) is not modelled: simavr 1.6's part keeps it in row 1's DDRAM");
        part_->cgram = true;
        hd.cursor = uint16_t(kScratch + (byte & 0x0F));  // glyph rows go where no row shows them
    } else if (byte == 0x01 || (byte & 0xFE) == 0x02) {  // clear, home
        if (byte == 0x01) {  // the part leaves the address and the direction as they were
            hd.cursor = 0;
            hd44780_set_flag(&hd, HD44780_FLAG_I_D, 1);
        }
        part_->cgram = false;
        exec_us = kLongExec_us;
        changed();
    } else if ((byte & 0xF0) == 0x30 && part_->init_step < 2) {  // the init sequence's 8-bit function sets
        exec_us = kInitExec_us[part_->init_step++];
    } else if ((byte & 0xFD) == 0x05 || (byte & 0xF8) == 0x18) {
        fault("display shift is not modelled by simavr 1.6's part (entry mode S=1 or shift S/C=1)");
    }
    part_->address = hd.cursor;
    busy_until_ = sim_.cycles() + uint64_t(exec_us) * sim_.frequency() / 1000000;
}

void Lcd::changed() {
    last_write_ = sim_.cycles();
    if (settle_s_ <= 0) return check_settled();
    if (check_armed_) return;
    check_armed_ = true;
    sim_.at_cycle(last_write_ + sim_.seconds_to_cycles(settle_s_), [this] { check_settled(); });
}

void Lcd::check_settled() {
    check_armed_ = false;
    const uint64_t due = last_write_ + sim_.seconds_to_cycles(settle_s_);
    if (settle_s_ > 0 && sim_.cycles() < due) {
        check_armed_ = true;
        sim_.at_cycle(due, [this] { check_settled(); });
        return;
    }
    flush();
}

void Lcd::flush() {
    const std::string now = text();
    if (now == reported_) return;
    reported_ = now;
    const double t = sim_.cycles_to_seconds(last_write_);
    for (auto& fn : listeners_) fn(t, line(0), line(1));
}

}  // namespace pssim
