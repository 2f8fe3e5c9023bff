// The ATmega88's 512-byte EEPROM: loaded from and saved to a file (a missing file is an erased, all-0xFF
// EEPROM), every byte write observed with its cycle, and the hardware's write time restored: simavr
// completes a write at once, so EEPE is held set for 3.4 ms (27 200 cycles at 8 MHz) after each write,
// as the firmware would see it on a board. A power cut can be scheduled at any cycle; if it falls inside
// a byte's write window that byte is left at an arbitrary value, as on hardware.
#pragma once
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "pssim/simulator.hpp"

struct avr_irq_t;

namespace pssim {

struct EepromWrite {
    uint64_t cycle;
    uint16_t address;
    uint8_t old_value;
    uint8_t value;
};

class Eeprom {
public:
    static constexpr uint16_t kSize = 512;
    static constexpr double kWriteTime = 3.4e-3;  // s, datasheet t_WD_EEPROM

    explicit Eeprom(Simulator& sim);

    // A missing file is an erased EEPROM (created at the first save); one that is not exactly kSize
    // bytes, not a regular file or not writable is refused (InputError) and left untouched.
    void load_file(const std::string& path);
    void save_file(const std::string& path) const;
    std::vector<uint8_t> contents() const;
    void set_contents(const std::vector<uint8_t>& bytes);

    const std::vector<EepromWrite>& writes() const { return writes_; }

    // Cuts power at `cycle`: the simulation stops there (run_* returns). Returns through was_cut().
    void cut_power_at(uint64_t cycle, uint32_t seed = 1);
    bool was_cut() const { return cut_; }
    // The address left arbitrary by the cut (-1 if the cut fell between writes).
    int torn_address() const { return torn_; }

private:
    static void on_eecr(::avr_irq_t*, uint32_t, void* param);
    void cut_now();

    Simulator& sim_;
    uint8_t* mem_ = nullptr;  // simavr's live EEPROM array
    uint8_t shadow_[kSize];   // the contents before the last observed write
    uint64_t write_cycles_;
    uint64_t busy_until_ = 0;
    std::vector<EepromWrite> writes_;
    bool cut_ = false;
    int torn_ = -1;
    std::mt19937 rng_;
};

}  // namespace pssim
