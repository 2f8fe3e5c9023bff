// The UART command shell (docs/protocol.md): one command per line, every reply one line starting with
// "ok" or "err N" (`events` adds its entries after the "ok" line). Lines longer than 64 characters, lines
// that lost bytes in a full receive buffer, unknown commands or names, malformed or out-of-range numbers
// and missing arguments give "err N" and change nothing. Input is always read; data lines give way to
// replies.
#pragma once

void shell_init();     // queues the greeting "ok pscontrol <version> ready"
void shell_service();  // reads the UART, answers one command or save when the reply fits, continues listings

// Shared with the operator panel (panel.cpp): the same text, the same step, the same save.
#include "control.hpp"
void put_param_value(pscontrol::ParamId id);  // as `get` prints it: "1.250", "ps"
const Sample& shell_sample();                 // the latest control step (the dashboard's values)
// Starts the shell's `save` for the panel (false: one is running): its end is answered by panel_saved(),
// its event carries the panel as the source.
bool shell_save_for_panel();
