// The simulated ATmega88: libsimavr 1.6 with its known defects handled once, here (see
// docs/simulation.md and ../shared/docs/simavr-1.6-notes.md):
//  - 8 MHz, AVCC = AREF = 5.000 V and LOG_WARNING set explicitly (simavr defaults: 1 MHz, 3.3 V, silent);
//  - no wall-clock sleep throttle and no UART poll-sleep in batch runs; real-time pacing only on request;
//  - the bootloader's start address as reset vector (fuses are not applied);
//  - fuse and lock reads from software answered with the chip's fuses (simavr returns flash bytes);
//  - a real power-on: PORF set, SRAM filled with a pattern; external reset sets EXTRF;
//  - the stack pointer watched against the end of .bss (simavr does not detect an overflow), with the
//    high-water mark read from the painted SRAM.
// Parts (PWM output, ADC feed, UART, EEPROM file, plants) attach to it through IRQs and cycle timers.
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "pssim/device_facts.hpp"
#include "pssim/fuses.hpp"

struct avr_t;

namespace pssim {

// Bad input from the user (missing or corrupt image, unreadable file): pssim exits with status 2.
class InputError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// The MCU of the product image (the MiniMEXLE's ATmega88): what a HEX image without a --mcu means.
constexpr const char* kProductMcu = "atmega88";
// The -mmcu an avr-gcc ELF was linked for ("atmega88"), or "" (HEX, or no device note).
std::string image_mcu(const std::string& path);
// requested if given, else what the application's (or the bootloader's) ELF says, else kProductMcu.
std::string resolve_mcu(const std::string& requested, const std::string& application, const std::string& bootloader);

enum class ResetKind { power_on, external, watchdog };

struct StackReport {
    uint16_t bss_end = 0;       // first free SRAM byte after .data/.bss (data-space address)
    uint16_t ramend = 0;        // the device's RAMEND (DeviceFacts): 0x4FF (ATmega88/168), 0x8FF (ATmega328P)
    uint16_t lowest_sp = 0;     // the lowest SP the watch saw
    uint16_t high_water = 0;    // lowest SRAM address the stack wrote to (from the paint)
    int free_bytes() const { return int(high_water) - int(bss_end); }
    bool overflowed = false;
};

class Simulator {
public:
    static constexpr uint8_t kSramPattern = 0xA5;

    // mcu: "atmega88" (the product, the MiniMEXLE's chip), "atmega168" or "atmega328p".
    explicit Simulator(uint32_t frequency_hz = 8000000, const std::string& mcu = "atmega88");
    ~Simulator();
    Simulator(const Simulator&) = delete;
    Simulator& operator=(const Simulator&) = delete;

    // Images: ELF (by its magic) or Intel HEX. The application first, then the bootloader, whose lowest
    // address becomes the reset vector (BOOTRST). Throws InputError with the file name on failure.
    void load_application(const std::string& path);
    void load_bootloader(const std::string& path);
    bool has_bootloader() const { return boot_address_ != 0; }
    uint32_t boot_address() const { return boot_address_; }

    // The fuse and lock bytes software reads (LPM after SPMCSR = BLBSET | SPMEN); the documented ones
    // for the device by default (documented_fuses). Not applied otherwise (clock, BOOTRST, ...).
    void set_fuses(const Fuses& f) { fuses_ = f; }
    const Fuses& fuses() const { return fuses_; }

    // Power-on reset: I/O cleared, SRAM painted, MCUSR = PORF, PC = reset vector. Call before running.
    void power_on();
    // External reset (the reset button): MCUSR = EXTRF, SRAM kept.
    void external_reset();

    // Runs until the simulated time (s) / for a duration; returns false if the AVR stopped
    // (crashed or `cli; sleep`).
    bool run_until(double t_s);
    bool run_for(double seconds) { return run_until(time() + seconds); }
    bool run_until_cycle(uint64_t cycle);
    // Stop request from a callback (e.g. scenario end); run_* returns true at the next chunk.
    void request_stop() { stop_requested_ = true; }

    uint64_t cycles() const;
    double time() const;
    double cycles_to_seconds(uint64_t c) const { return double(c) / frequency_; }
    uint64_t seconds_to_cycles(double s) const { return uint64_t(s * frequency_ + 0.5); }
    uint32_t frequency() const { return frequency_; }
    uint32_t flash_size() const;
    // SRAM, register addresses and bits of the simulated device, from libsimavr (device_facts.hpp).
    const DeviceFacts& device() const { return device_; }

    // Real-time pacing for interactive clients: simulated time follows wall time x speed (0 = off).
    void set_realtime(double speed) { realtime_speed_ = speed; }

    // Profiling: called after every instruction (or sleep chunk) with the PC it started at and the
    // cycles it took. Leave unset in normal runs.
    void set_instruction_hook(std::function<void(uint32_t pc, uint64_t cycles)> fn) { instruction_hook_ = std::move(fn); }
    // The address and size of a code symbol of the application ELF (via libelf); false if absent.
    bool code_symbol(const std::string& name, uint32_t& address, uint32_t& size) const;

    // Calls fn once at an absolute cycle (>= now).
    void at_cycle(uint64_t cycle, std::function<void()> fn);
    // Calls fn inside every avr_reset (power-on, external, watchdog), after simavr's own modules.
    void on_reset(std::function<void()> fn) { reset_listeners_.push_back(std::move(fn)); }

    StackReport stack_report() const;
    std::string state_name() const;
    bool stopped() const;
    // Problems found at start-up or during the run (unsupported timer modes, stack overflow, ...).
    const std::vector<std::string>& warnings() const { return warnings_; }
    void warn(const std::string& w);

    avr_t* avr() { return avr_; }
    const avr_t* avr() const { return avr_; }
    uint8_t data(uint16_t addr) const;

private:
    struct Timer;
    struct ResetHook;
    struct FuseReads;
    void load_image(const std::string& path, bool bootloader);
    void pace();
    // simavr 1.6 runs a polling loop with interrupts off up to its next cycle timer in one avr_run,
    // whatever run_cycle_limit says: with only Timer1 at /1024 that is 2^26 cycles (8.4 s). A recurring
    // timer bounds every chunk (docs/simulation.md).
    void arm_chunk_bound();
    void watch_stack();

    avr_t* avr_ = nullptr;
    uint32_t frequency_;
    uint32_t boot_address_ = 0;
    uint16_t bss_end_ = 0;
    uint16_t lowest_sp_ = 0xFFFF;
    uint8_t low_readings_ = 0;
    bool overflow_reported_ = false;
    bool stop_requested_ = false;
    double realtime_speed_ = 0;
    double wall_start_ = -1;
    uint64_t cycle_start_ = 0;
    std::vector<std::unique_ptr<Timer>> timers_;
    std::unique_ptr<ResetHook> hook_;
    std::unique_ptr<FuseReads> fuse_reads_;
    DeviceFacts device_;
    Fuses fuses_;
    std::vector<std::string> warnings_;
    std::function<void(uint32_t, uint64_t)> instruction_hook_;
    std::vector<std::function<void()>> reset_listeners_;
    std::string app_path_;
};

}  // namespace pssim
