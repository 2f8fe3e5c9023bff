// What the host build of avr/app/shell.cpp talks to instead of the chip (shell_stubs.cpp): the UART as
// a queue of received bytes and a string of sent ones, the controller's parameter set, the store's
// records and the event log, each recorded so that fuzz_shell.cpp can check what the shell did.
#pragma once
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "psapp/eeprom_layout.hpp"

namespace shell_host {

struct World {
    std::deque<char> rx;            // bytes the shell has not read yet (0: kUartLost)
    std::string tx;                 // everything the shell sent
    pscontrol::ParamSet params;     // control_params()
    int sets = 0, replaces = 0;     // control_set / control_replace calls
    bool saving = false;            // a save begun, not yet serviced
    bool have_record = false;       // a save has completed: store_load gives `saved`
    pscontrol::ParamSet saved;
    uint16_t save_seq = 0;
    std::vector<pscontrol::EventKind> events;
};
World& world();
void reset_world();  // defaults, nothing received or sent, no record, no events

}  // namespace shell_host
