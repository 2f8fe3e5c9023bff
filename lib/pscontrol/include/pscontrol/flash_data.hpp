// Constant tables live in flash on the AVR (avr-gcc would copy them to the 1 KB of SRAM otherwise) and
// in ordinary memory on the host; these helpers read them the same way on both.
#pragma once
#include <stdint.h>
#include <string.h>

#if defined(__AVR__)
#include <avr/pgmspace.h>
#define PSC_FLASH PROGMEM
inline void psc_flash_copy(void* dst, const void* src, size_t n) { memcpy_P(dst, src, n); }
inline uint8_t psc_flash_byte(const void* p) { return pgm_read_byte(p); }
inline uint32_t psc_flash_u32(const uint32_t* p) { return pgm_read_dword(p); }
inline int psc_flash_strcmp(const char* ram, const char* flash) { return strcmp_P(ram, flash); }
#else
#define PSC_FLASH
inline void psc_flash_copy(void* dst, const void* src, size_t n) { memcpy(dst, src, n); }
inline uint8_t psc_flash_byte(const void* p) { return *static_cast<const uint8_t*>(p); }
inline uint32_t psc_flash_u32(const uint32_t* p) { return *p; }
inline int psc_flash_strcmp(const char* ram, const char* flash) { return strcmp(ram, flash); }
#endif
