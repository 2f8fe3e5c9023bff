// The event log: reset causes, mode and parameter changes, saves, EEPROM errors, saturation. Every
// event gets a sequence number and the sample index; it is queued in RAM and persisted into the EEPROM
// ring (32 entries, oldest overwritten) by the non-blocking writer. `events` lists the ring, oldest first.
#pragma once
#include <stdint.h>

#include "psapp/eeprom_layout.hpp"

void events_init();                                    // reads the ring: continues its sequence
void event(pscontrol::EventKind kind, uint8_t arg);
void event(pscontrol::EventKind kind);  // arg 0: one LDI here, not at each of the callers
// The source of the events that follow, ORed into their arg: pscontrol::kEventFromPanel while the panel
// changes the state (control_set logs the change itself), 0 (the shell, the firmware) again after it.
extern uint8_t g_event_source;
void events_note_sample(uint32_t n);  // the sample index events are stamped with
void events_service();  // starts the next EEPROM write when the writer is idle (ee_service() writes it)
// events lost: the RAM queue was full (`status` reads it by address: shell.cpp's kDropCounters)
extern uint16_t g_events_lost;

// Listing: events_list_begin(), then events_list_next() until false.
void events_list_begin();
bool events_list_next(pscontrol::Event& e);
