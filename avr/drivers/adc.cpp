#include "adc.hpp"

#include <avr/interrupt.h>
#include <avr/io.h>

#include "../board/board_map.hpp"

namespace {
volatile uint8_t g_channel;
}

void adc_init() {
    DIDR0 = (1 << board::kPlantAdcChannel) | (1 << board::kSetpointAdcChannel);  // no digital input buffers
    ADMUX = (1 << REFS0) | board::kPlantAdcChannel;
    ADCSRA = (1 << ADEN) | (1 << ADIE) | (1 << ADPS2) | (1 << ADPS1);  // /64
}

void adc_start(uint8_t channel) {
    g_channel = channel;
    ADMUX = uint8_t((1 << REFS0) | (channel & 7));
    ADCSRA |= 1 << ADSC;
}

ISR(ADC_vect) { on_adc(g_channel, ADC); }
