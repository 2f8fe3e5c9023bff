// Host stand-in for avr-libc's <avr/interrupt.h>, for the host build of avr/app/shell.cpp
// (tests/fuzz/fuzz_shell): one thread, no interrupts, so cli() and sei() do nothing.
#pragma once

inline void cli() {}
inline void sei() {}
