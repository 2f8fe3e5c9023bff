// What `version` (and the greeting after reset) says: "pscontrol 0.3.0 p3 atmega88", the firmware's
// version, the protocol's (psapp/protocol_codes.hpp: psctl refuses one it does not know) and the chip
// (psctl flash checks --part against it).
#pragma once
#define PSCONTROL_VERSION "0.3.0"
#define PSCONTROL_PROTOCOL "p3"  // = pscontrol::kProtocolVersion (static_assert in shell.cpp)
#if defined(__AVR_ATmega88__)
#define PSCONTROL_MCU "atmega88"
#elif defined(__AVR_ATmega168__)
#define PSCONTROL_MCU "atmega168"
#elif defined(__AVR_ATmega328P__)
#define PSCONTROL_MCU "atmega328p"
#else
#error "which chip? (version.hpp)"
#endif
#define PSCONTROL_IDENT "pscontrol " PSCONTROL_VERSION " " PSCONTROL_PROTOCOL " " PSCONTROL_MCU
