#include "event_log.hpp"

#include "ee_writer.hpp"

using namespace pscontrol;

namespace {
// A power of two: an event's queue entry is its seq % kQueue, so the queue needs no head index.
constexpr uint8_t kQueue = 8;
static_assert(kEventRingEntries * kEventEntrySize == 256, "8-bit offsets into the ring");

// Every event has its place by its seq: the queue holds seqs oldest .. next.seq - 1 (already in their
// EEPROM form), the ring entry seq % 32 the 32 before them. The writer copies the oldest queued entry
// into the ring; it leaves the queue when that write has finished (the writer increments `oldest`).
struct EventLog {
    Event next;      // the next event's seq and sample index: event() fills in kind and arg
    uint8_t oldest;  // the oldest queued seq's low byte: the queue and the listing's window are < 256 long
    uint8_t list_seq;  // the next seq to list, its low byte (as `oldest`)
    uint8_t queue[kQueue * kEventEntrySize];
} g_log;

// The log reached through a pointer register: LDD/STD with a displacement (2 bytes), not LDS/STS (4)
EventLog& log_by_pointer() {
    EventLog* l = &g_log;
    asm("" : "+b"(l));  // the compiler forgets that the address is a constant
    return *l;
}

// seq's entry: its offset in the ring; the same offset masked is its place in the queue
uint8_t ring_offset(uint16_t seq) { return uint8_t(uint8_t(seq) * kEventEntrySize); }
uint8_t* queued(EventLog& l, uint8_t offset) { return l.queue + (offset & (kQueue * kEventEntrySize - 1)); }
uint8_t queued_count(const EventLog& l) { return uint8_t(uint8_t(l.next.seq) - l.oldest); }
void read_entry(uint8_t offset, uint8_t* b) { ee_read(kEventRingAddress + offset, b, kEventEntrySize); }
}  // namespace

void events_init() {
    bool any = false;
    uint16_t next = 0;
    uint8_t offset = 0;
    do {
        asm("" : "+r"(offset));  // the loop ends at the offset's wrap-around, no counter of its own (8 B)
        Event e;
        uint8_t* const b = reinterpret_cast<uint8_t*>(&e);  // read and decoded in place
        read_entry(offset, b);
        if (!decode_event(b, e)) continue;
        // wrap-around safe; the ring's entries are < 32 seqs apart: their low bytes compare (8-bit code)
        if (!any || int8_t(b[0] - uint8_t(next)) >= 0) next = uint16_t(e.seq + 1);
        any = true;
    } while ((offset += kEventEntrySize) != 0);
    EventLog& l = log_by_pointer();  // after the loop's calls: no register pair kept across them
    l.next.seq = next;
    l.oldest = uint8_t(next);
}

uint8_t g_event_source;
uint16_t g_events_lost;

void event(EventKind kind, uint8_t arg) {
    EventLog& l = log_by_pointer();
    if (queued_count(l) == kQueue) {
        ++g_events_lost;
        return;
    }
    l.next.kind = kind;
    l.next.arg = uint8_t(arg | g_event_source);
    encode_event(l.next, queued(l, ring_offset(l.next.seq)));
    ++l.next.seq;
}

// event(kind, 0) as LDI and RJMP (the compiler makes it a call and a return)
__attribute__((naked, noinline)) void event(EventKind) {
    void (*const with_arg)(EventKind, uint8_t) = event;
    asm volatile("ldi r22, 0\n\trjmp %x0" ::"i"(with_arg));
}

void events_service() {
    EventLog& l = g_log;
    const uint8_t offset = ring_offset(l.oldest);
    // refused while a write runs, this entry's own too: the entry is written once
    if (queued_count(l)) ee_begin(kEventRingAddress + offset, queued(l, offset), kEventEntrySize, l.oldest);
}

void events_note_sample(uint32_t n) {
    uint8_t* const s = reinterpret_cast<uint8_t*>(&log_by_pointer().next.sample);  // 24 bits stored: 3 stores
    s[0] = uint8_t(n);
    s[1] = uint8_t(n >> 8);
    s[2] = uint8_t(n >> 16);
}


// The listing, by seq: the 32 before the queue from the ring (a torn entry, or one that holds another
// seq, is skipped), then the queue, so a just-logged event is listed too. The ring entry being
// overwritten needs no test of its own: its seq's low byte is written first and always changes (by 32).
// Seqs are compared by their low bytes (8-bit code): the window is 40 long, and the ring's entries are
// written in seq order, so an entry with the right low byte holds the seq itself.
void events_list_begin() {
    EventLog& l = g_log;
    l.list_seq = uint8_t(l.oldest - kEventRingEntries);
}

bool events_list_next(Event& e) {
    EventLog& l = log_by_pointer();
    uint8_t* const b = reinterpret_cast<uint8_t*>(&e);  // a ring entry is read into e and decoded in place
    for (;;) {
        const uint8_t seq = l.list_seq;
        if (uint8_t(seq ^ uint8_t(l.next.seq)) == 0) return false;  // 8-bit compares (not promoted to int)
        l.list_seq = uint8_t(seq + 1);
        const uint8_t offset = ring_offset(seq);
        const uint8_t* entry = b;
        if (int8_t(seq - l.oldest) >= 0) entry = queued(l, offset);
        else read_entry(offset, b);
        if (decode_event(entry, e) && uint8_t(b[0] ^ seq) == 0) return true;  // b[0]: e.seq's low byte
    }
}
