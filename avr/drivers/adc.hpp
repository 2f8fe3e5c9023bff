// ADC: AVCC reference, 125 kHz ADC clock (8 MHz / 64, within the datasheet's 50-200 kHz for 10 bits),
// one conversion per adc_start(), the result delivered to the application's on_adc() from the ADC
// interrupt (reading ADC there also clears ADIF correctly, which simavr 1.6 gets wrong for polling).
#pragma once
#include <stdint.h>

void adc_init();
void adc_start(uint8_t channel);  // ADMUX is changed only between conversions
void on_adc(uint8_t channel, uint16_t code);  // defined by the application, interrupt context
