// The UART command shell (docs/protocol.md): one command per line, every reply one line starting with
// "ok" or "err N" (`events` adds its entries after the "ok" line). Lines longer than 64 characters, lines
// that lost bytes in a full receive buffer, unknown commands or names, malformed or out-of-range numbers
// and missing arguments give "err N" and change nothing. Input is always read; data lines give way to
// replies.
#pragma once

void shell_init();     // queues the greeting "ok pscontrol <version> ready"
void shell_service();  // reads the UART, answers one command or save when the reply fits, continues listings
