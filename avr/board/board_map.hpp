// The MiniMEXLE board as this project uses it: the one place that names pins, channels, clock and
// baud rate. Plain constants (no <avr/io.h>), so the simavr harness and the host tools read the same
// facts as the firmware.
#pragma once
#include <stdint.h>

namespace board {

constexpr uint32_t kCpuHz = 8000000;        // ATmega88 internal RC oscillator

// PWM into the RC: Timer1 OC1A on PB1, fast PWM 10-bit (mode 7), prescaler 8 -> T_OP = 1.024 ms.
constexpr uint8_t kPwmPortBBit = 1;
constexpr uint16_t kPwmTop = 1023;
constexpr uint16_t kPwmPrescaler = 8;

// ADC: AVCC = 5.000 V reference. PC0..PC3 carry the MiniMEXLE's buttons and LCD data lines, so the
// capacitor voltage goes to ADC5 (PC5) and the optional setpoint potentiometer to ADC4 (PC4).
constexpr uint16_t kAdcRefMillivolts = 5000;
constexpr uint8_t kPlantAdcChannel = 5;
constexpr uint8_t kSetpointAdcChannel = 4;

// UART0 38400 8N1 with U2X: UBRR = 25, 0.2 % baud error at 8 MHz.
constexpr uint32_t kUartBaud = 38400;

// The RC plant of the experiment (Chamraz & Balogh): R = 10 kOhm, C = 50 uF, load 20 kOhm.
constexpr double kPlantR = 10e3;
constexpr double kPlantC = 50e-6;
constexpr double kLoadR = 20e3;

// The operator panel (docs/panel.md): an HD44780-compatible 2 x 16 character LCD in 4-bit mode, write
// only (R/W tied low: the datasheet's delays, never the busy flag), and the buttons S1..S4, which share
// the LCD's data lines. A pressed button pulls its line low; the lines are read with E low, PC0..PC3 as
// inputs with pull-ups, after a short settling delay.
constexpr uint8_t kLcdDataPortCShift = 0;     // D4..D7 = PC0..PC3
constexpr uint8_t kLcdDataPortCMask = 0x0F;
constexpr uint8_t kLcdRsPortDBit = 4;         // RS = PD4
constexpr uint8_t kLcdEPortDBit = 7;          // E = PD7
constexpr uint8_t kLcdColumns = 16;
constexpr uint8_t kLcdRows = 2;
constexpr uint8_t kButtonCount = 4;
constexpr uint8_t kButtonPortCBit[kButtonCount] = {0, 1, 2, 3};  // S1..S4 = PC0..PC3
constexpr uint8_t kButtonSettleMicroseconds = 5;  // after switching PC0..PC3 to inputs, before reading

}  // namespace board
