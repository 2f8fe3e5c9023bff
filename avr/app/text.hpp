// Writing one line of text to the UART with as little code as possible (no printf: it would cost 1.5 KB
// of flash): the pieces go straight into the TX buffer, so the caller first makes sure the whole line
// fits (uart_tx_free) and that nothing else writes until it is ended. The operator panel prints with the
// same functions into its screen buffer: while g_text_to is set, the characters go there instead.
#pragma once
#include <stdint.h>

extern char* g_text_to;  // nullptr: the UART; else the next character's place (the caller keeps it in bounds)
// Back to the UART: only the high byte cleared, which line_c() tests (a buffer in SRAM, at 0x100 or
// above, never has 0 there): one STS, not two
inline void line_to_uart() { reinterpret_cast<uint8_t*>(&g_text_to)[1] = 0; }

// A string in flash; returns the address after its NUL, the next of "\0"-separated strings.
const char* line_P(const char* flash_s);
void line_c(char c);
void line_space();  // line_c(' ') in one call (2 B less at each)
void line_u(uint32_t v);  // decimal
// the same for a 16-bit number: one zero extension here, not at every call
__attribute__((noinline)) void line_u16(uint16_t v);
void line_u8(uint8_t v);  // the same for a byte
void line_fixed(uint32_t v, uint8_t decimals);  // v / 10^decimals with its decimals ("0.037")
void line_i(int16_t v);
void line_end();          // CR LF
void line_err(uint8_t code);  // "err N" (without the CR LF)
// The longest reply (docs/protocol.md), without its CR LF: the shell starts one only when it fits.
constexpr uint8_t kLineMax = 120;  // the TX buffer holds 127 bytes
