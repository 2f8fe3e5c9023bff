// The chip and the application's other modules, for the host build of avr/app/shell.cpp: the shell's
// own code is the firmware's, everything it calls is here (shell_stubs.hpp).
#include "shell_stubs.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "../../../avr/app/control.hpp"
#include "../../../avr/app/event_log.hpp"
#include "../../../avr/app/sampler.hpp"
#include "../../../avr/app/store.hpp"
#include "../../../avr/app/text.hpp"
#include "../../../avr/drivers/bootloader.hpp"
#include "../../../avr/drivers/reset_cause.hpp"
#include "../../../avr/drivers/uart.hpp"

using namespace pscontrol;

uint8_t GPIOR0, GPIOR1, GPIOR2;

namespace shell_host {
World& world() {
    static World w;
    return w;
}
void reset_world() {
    World& w = world();
    w = World();
    default_params(w.params);
    GPIOR0 = GPIOR1 = GPIOR2 = 0;  // what a reset leaves
}
}  // namespace shell_host

using shell_host::world;

// UART: the shell always has room (the TX buffer drains between passes: what it sends is kept whole)
bool uart_get(char& c) {
    if (world().rx.empty()) return false;
    c = world().rx.front();
    world().rx.pop_front();
    return true;
}
void uart_put(char c) { world().tx += c; }
uint8_t uart_tx_free() { return 127; }
bool uart_write(const char* s) {
    world().tx += s;
    return true;
}
// the loss counters `status` reads by address
namespace uart_detail {
volatile uint16_t g_rx_dropped;
uint16_t g_tx_dropped;
}  // namespace uart_detail
volatile sampler_detail::Sampler sampler_detail::g_s;

// text.hpp: the firmware's output helpers (text.cpp is AVR assembler), the same text
char* g_text_to = nullptr;
const char* line_P(const char* s) {
    world().tx += s;
    return s + std::strlen(s) + 1;  // where the next "\0"-separated piece starts
}
void line_c(char c) { world().tx += c; }
void line_space() { line_c(' '); }
void line_u(uint32_t v) { world().tx += std::to_string(v); }
void line_u16(uint16_t v) { line_u(v); }
void line_u8(uint8_t v) { line_u(v); }
void line_fixed(uint32_t v, uint8_t decimals) {
    char buf[12];
    format_decimal(v, decimals, buf);
    world().tx += buf;
}
void line_i(int16_t v) { world().tx += std::to_string(v); }
void line_end() { world().tx += "\r\n"; }
void line_err(uint8_t code) { world().tx += "err " + std::to_string(code); }

// no boot section: `boot` is refused, avrdude's sync is an ordinary line
bool bootloader_present() { return false; }
void bootloader_enter() {
    std::fputs("bootloader_enter() without a bootloader\n", stderr);
    std::abort();
}
EventKind reset_kind() { return EventKind::reset_power_on; }

// control: every set the shell passes on is taken (the laws' own checks are tests/unit's)
const ParamSet& control_params() { return world().params; }
Status control_set(ParamId id, int32_t raw) {
    ++world().sets;
    world().params.set(id, raw);
    return Status::ok;
}
Status control_replace(const ParamSet& p) {
    ++world().replaces;
    world().params = p;
    return Status::ok;
}
// a step every pass, so that `log on` makes data lines
bool control_take_sample(Sample& s) {
    s = Sample{1234, 600, 590, 300, 0, uint8_t(world().params.get(ParamId::mode))};
    return true;
}

// events: recorded; the listing shows two fixed entries
uint8_t g_event_source;
void event(EventKind kind, uint8_t) { world().events.push_back(kind); }
void event(EventKind kind) { event(kind, 0); }
uint16_t g_events_lost;
static uint8_t g_listed;
void events_list_begin() { g_listed = 0; }
bool events_list_next(Event& e) {
    if (g_listed >= 2) return false;
    e = Event{uint16_t(g_listed + 1), g_listed ? EventKind::saved : EventKind::reset_power_on, 0, 77u * g_listed};
    ++g_listed;
    return true;
}

// store: a save completes at the next service; load gives the last saved set
bool store_load(ParamSet& p, StoreState& st) {
    if (!world().have_record) return false;
    p = world().saved;
    st = StoreState{0, {world().save_seq, 0}, 0};
    return true;
}
bool store_save_begin(const ParamSet& p) {
    if (world().saving) return false;
    world().saving = true;
    world().saved = p;
    return true;
}
bool store_busy() { return world().saving; }
bool store_service(bool& ok, uint8_t& slot, uint16_t& seq) {
    if (!world().saving) return false;
    world().saving = false;
    world().have_record = true;
    ok = true;
    slot = 0;
    seq = ++world().save_seq;
    return true;
}
