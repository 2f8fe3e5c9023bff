// The UART command shell (docs/protocol.md): one command per line, every reply one line starting with
// "ok" or "err <reason>" (`events` adds its entries after the "ok" line). Lines longer than 64
// characters, unknown commands or names, malformed or out-of-range numbers and missing arguments give
// "err ..." and change nothing.
#pragma once

void shell_init();
void shell_service();  // reads the UART (when a reply would fit), runs commands, continues listings
