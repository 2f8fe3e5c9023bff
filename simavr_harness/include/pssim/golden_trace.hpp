// Golden traces: a compact, diffable text record of what the chip did to the outside world, one event
// per line stamped with its cycle (docs/testing.md), and the replay check against a recorded one.
//
//   # pssim golden trace 1                 header: how the run was made (GoldenHeader), so a check can
//   # firmware fw/pscontrol.elf            replay it without the options being repeated
//   0 reset PORF                           a reset and the MCUSR flags the firmware sees
//   160233 tx "ok pscontrol 1.0 ready\n" +47840   UART bytes out: first byte's cycle, text, last byte after
//   180000 rx "set w 3\n" +14560           UART bytes in (the same; a line ends at \n or a pause)
//   4001234 oc1a 512                       OCR1A as the firmware left it (writes within 32 cycles merged)
//   4001300 adc5 612                       an ADC start on channel 5 and the code it converts
//   4001300 adc5 612 x40/16000             ... 40 starts 16000 cycles apart, each converting 612
//   5000000 ee 0x012=0x3a                  an EEPROM byte write (address, new value)
//   5080000 lcd "w3.000V y2.998V " "m4.120V AUTO ^  "   the LCD's two rows once an update has settled
//   76000000 stack high_water=0x4a1 free=312    at the end: the stack's high-water mark,
//   76000000 sram fnv1a=0123456789abcdef        and hashes of SRAM and EEPROM
//   76000000 eeprom fnv1a=0123456789abcdef
#pragma once
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "pssim/board.hpp"

namespace pssim {

// The header: ordered "key value" fields after "# pssim golden trace 1". Keys: driver, firmware,
// bootloader, mcu, scenario, plant, set (repeatable), duration. Paths as the recorder chose to write them.
struct GoldenHeader {
    std::vector<std::pair<std::string, std::string>> fields;
    std::string get(const std::string& key, const std::string& fallback = "") const;
    std::vector<std::string> all(const std::string& key) const;
    void add(const std::string& key, const std::string& value) { fields.emplace_back(key, value); }
};

struct GoldenFile {
    GoldenHeader header;
    std::vector<std::string> events;  // the lines after the header
};
// Throws InputError naming the file and line for anything that is not a golden trace.
GoldenFile read_golden(const std::string& path);
void write_golden(const std::string& path, const GoldenHeader& h, const std::vector<std::string>& events);

// The first event that differs between a recorded and a replayed trace.
struct GoldenMismatch {
    size_t index = 0;        // 0-based event number
    uint64_t cycle = 0;      // the cycle the differing event starts at (the earlier of both)
    std::string expected;    // the recorded line, or "(end of trace)"
    std::string got;         // the replayed line, or "(end of trace)"
    uint32_t pc = 0;         // where the chip was when the replayed event started (byte address)
    std::string function;    // the ELF function containing pc, or "" if unknown
};
// The message pssim and the drivers print (docs/testing.md shows one).
std::string describe(const GoldenMismatch& m, const std::string& file, uint32_t frequency_hz);

// Records the events of a board while it runs. Construct after the Board, before board.start() (so it
// sees the power-on); call finish() after the run. In check mode (expect()), every completed line is
// compared with the recorded one as it is made, so the PC of the first difference is the chip's.
class GoldenRecorder {
public:
    // elf_images: application and bootloader ELF files for the function names (HEX or "" skipped).
    GoldenRecorder(Board& board, const std::vector<std::string>& elf_images);
    ~GoldenRecorder();
    GoldenRecorder(const GoldenRecorder&) = delete;
    GoldenRecorder& operator=(const GoldenRecorder&) = delete;

    void expect(std::vector<std::string> recorded);
    // Closes the open lines and adds the stack and hash lines; idempotent.
    void finish();
    const std::vector<std::string>& events() const;
    // After finish(): the first difference in check mode (also a shorter or longer replay).
    std::optional<GoldenMismatch> mismatch() const;

    struct Impl;

private:
    std::shared_ptr<Impl> impl_;  // shared with the board's listeners, which outlive the recorder
};

// "fw/pscontrol.elf" for a path under base (the build tree), the absolute path otherwise ("-" for "");
// with up, "../x" paths too (a scenario beside the golden file's directory). path_from undoes it.
std::string path_relative_to(const std::string& path, const std::string& base, bool up = false);
std::string path_from(const std::string& stored, const std::string& base);

}  // namespace pssim
