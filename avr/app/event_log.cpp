#include "event_log.hpp"

#include "ee_writer.hpp"

using namespace pscontrol;

namespace {
constexpr uint8_t kQueue = 6;
Event g_queue[kQueue];
uint8_t g_head, g_count;
uint16_t g_next_seq, g_lost;
uint8_t g_entry[kEventEntrySize];  // the entry being written
bool g_writing;
uint8_t g_list_index, g_list_left;
uint32_t g_sample;

uint16_t slot_address(uint16_t seq) { return kEventRingAddress + (seq % kEventRingEntries) * kEventEntrySize; }

bool read_entry(uint8_t i, Event& e) {
    uint8_t b[kEventEntrySize];
    ee_read(kEventRingAddress + i * kEventEntrySize, b, kEventEntrySize);
    return decode_event(b, e);
}
}  // namespace

void events_init() {
    bool any = false;
    uint16_t newest = 0;
    for (uint8_t i = 0; i < kEventRingEntries; ++i) {
        Event e;
        if (!read_entry(i, e)) continue;
        if (!any || int16_t(e.seq - newest) > 0) newest = e.seq;
        any = true;
    }
    g_next_seq = any ? uint16_t(newest + 1) : 0;
}

void event(EventKind kind, uint8_t arg) {
    if (g_count == kQueue) {
        ++g_lost;
        return;
    }
    Event& e = g_queue[(g_head + g_count) % kQueue];
    e.seq = g_next_seq++;
    e.sample = g_sample;
    e.kind = kind;
    e.arg = arg;
    ++g_count;
}

void events_service() {
    if (g_writing) {
        if (ee_service()) g_writing = false;
        return;
    }
    if (!g_count || !ee_idle()) return;
    const Event& e = g_queue[g_head];
    encode_event(e, g_entry);
    if (ee_begin(slot_address(e.seq), g_entry, kEventEntrySize)) {
        g_writing = true;
        g_head = uint8_t((g_head + 1) % kQueue);
        --g_count;
    }
}

void events_note_sample(uint32_t n) { g_sample = n; }

uint16_t events_lost() { return g_lost; }

uint8_t events_count() {
    uint8_t n = 0;
    events_list_begin();
    for (Event e; events_list_next(e);) ++n;
    return n;
}

// The listing: the EEPROM ring from its oldest slot, then the entry being written, then the queue (the
// events not persisted yet), so a just-logged event is listed too.
void events_list_begin() {
    g_list_index = uint8_t(g_next_seq % kEventRingEntries);
    g_list_left = uint8_t(kEventRingEntries + 1 + kQueue);
}

bool events_list_next(Event& e) {
    const uint16_t writing = g_writing ? uint16_t(g_entry[0] | (g_entry[1] << 8)) : 0xFFFF;
    while (g_list_left) {
        const uint8_t left = --g_list_left;
        if (left > kQueue) {  // the ring
            const uint8_t i = g_list_index;
            g_list_index = uint8_t((g_list_index + 1) % kEventRingEntries);
            if (read_entry(i, e) && !(g_writing && i == writing % kEventRingEntries)) return true;
        } else if (left == kQueue) {  // in flight
            if (g_writing && decode_event(g_entry, e)) return true;
        } else {  // queued, oldest first
            const uint8_t k = uint8_t(kQueue - 1 - left);
            if (k < g_count) {
                e = g_queue[(g_head + k) % kQueue];
                return true;
            }
        }
    }
    return false;
}
