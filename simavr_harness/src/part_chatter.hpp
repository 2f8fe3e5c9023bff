// libsimavrparts 1.6's hd44780 part printf()s on stdout: two "LCD: 37uS is 296 cycles for your AVR"
// lines at init, then "hd44780_write_data 41" / "hd44780_write_command 80" for every byte the firmware
// writes, "... activating 4 bits mode" and "... write when still BUSY". stdout is pssim's output (the
// metrics table, --lcd), so those lines are dropped here.
#pragma once

namespace pssim {

// Installs, once per process, a filter as C's `stdout` (glibc: a plain variable a program may set) that
// drops the part's lines and passes every other byte at once to the original stream, flushed (so
// printf and std::cout, which keeps writing to the original stream, stay in order, and fflush(stdout)
// still means it).
void silence_part_chatter();

}  // namespace pssim
