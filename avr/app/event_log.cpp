#include "event_log.hpp"

#include "ee_writer.hpp"

using namespace pscontrol;

namespace {
constexpr uint8_t kQueue = 7;  // the entry being written included

// One struct behind one pointer: the fields are reached by displacement (LDD/STD), not 4-byte LDS/STS.
struct EventLog {
    // The events not persisted yet, already in their EEPROM form, oldest at `head`. While `writing`,
    // the writer copies queue[head] into the ring; it leaves the queue when that write has finished.
    uint8_t queue[kQueue][kEventEntrySize];
    uint8_t head, count;
    bool writing;
    uint16_t next_seq, lost;
    uint32_t sample;
    uint8_t list_index, list_left;
} g_log;

uint16_t ring_address(uint8_t i) { return kEventRingAddress + i * kEventEntrySize; }
uint8_t ring_index(const uint8_t* entry) { return entry[0] % kEventRingEntries; }  // seq % 32

bool read_entry(uint8_t i, Event& e) {
    uint8_t b[kEventEntrySize];
    ee_read(ring_address(i), b, kEventEntrySize);
    return decode_event(b, e);
}
}  // namespace

void events_init() {
    EventLog& l = g_log;
    bool any = false;
    for (uint8_t i = 0; i < kEventRingEntries; ++i) {
        Event e;
        if (!read_entry(i, e)) continue;
        if (!any || int16_t(e.seq - l.next_seq) >= 0) l.next_seq = uint16_t(e.seq + 1);
        any = true;
    }
}

void event(EventKind kind, uint8_t arg) {
    EventLog& l = g_log;
    if (l.count == kQueue) {
        ++l.lost;
        return;
    }
    uint8_t k = uint8_t(l.head + l.count++);
    if (k >= kQueue) k -= kQueue;
    encode_event({l.next_seq++, kind, arg, l.sample}, l.queue[k]);
}

void events_service() {
    EventLog& l = g_log;
    if (!l.writing) {
        if (l.count) l.writing = ee_begin(ring_address(ring_index(l.queue[l.head])), l.queue[l.head], kEventEntrySize);
        return;
    }
    if (!ee_service()) return;
    l.writing = false;
    if (++l.head == kQueue) l.head = 0;
    --l.count;
}

void events_note_sample(uint32_t n) { g_log.sample = n; }

uint16_t events_lost() { return g_log.lost; }

uint8_t events_count() {
    uint8_t n = 0;
    events_list_begin();
    for (Event e; events_list_next(e);) ++n;
    return n;
}

// The listing: the EEPROM ring from its oldest slot (less the one being written), then the queue (the
// events not persisted yet, the one being written first), so a just-logged event is listed too.
void events_list_begin() {
    EventLog& l = g_log;
    l.list_index = uint8_t(l.next_seq % kEventRingEntries);
    l.list_left = uint8_t(kEventRingEntries + kQueue);
}

bool events_list_next(Event& e) {
    EventLog& l = g_log;
    while (l.list_left) {
        const uint8_t left = --l.list_left;
        if (left >= kQueue) {  // the ring
            const uint8_t i = l.list_index;
            l.list_index = uint8_t((i + 1) % kEventRingEntries);
            if (!(l.writing && i == ring_index(l.queue[l.head])) && read_entry(i, e)) return true;
        } else {  // queued, oldest first
            const uint8_t k = uint8_t(kQueue - 1 - left);
            if (k < l.count) {
                uint8_t q = uint8_t(l.head + k);
                if (q >= kQueue) q -= kQueue;
                return decode_event(l.queue[q], e);
            }
        }
    }
    return false;
}
