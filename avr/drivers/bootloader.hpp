// Entering the bootloader from the running application (docs/bootloader.md): the `boot` command, and
// avrdude's STK500 sync arriving at the start of a line (MiniMEXLE has no DTR auto-reset).
#pragma once

bool bootloader_present();  // the boot section holds code
// Writes the hand-over marker and lets the watchdog reset the chip after ~60 ms, time for the TX buffer
// (128 bytes at 38400 baud: 33 ms) to go out. Never returns.
[[noreturn]] void bootloader_enter();
