#include "store.hpp"

#include "ee_writer.hpp"

using namespace pscontrol;

namespace {
enum class Save : uint8_t { idle, pending, writing, written };  // the writer moves writing -> written
struct Store {
    uint8_t record[kRecordSize];  // the record being saved; else the slot being checked
    Save state;
    uint8_t slot;
    uint16_t seq;
} g_store;

// The store reached through a pointer register: LDD/STD with a displacement (2 bytes), not LDS/STS (4)
Store& store() {
    Store* s = &g_store;
    asm("" : "+b"(s));  // the compiler forgets that the address is a constant
    return *s;
}

// Both slots' verdicts (the bad ones as bits) and sequence numbers, each slot read into the record buffer
// (no ParamSet copy); returns the newest record's sequence number (0 on an EEPROM without a valid record).
uint16_t scan(StoreState& st) {
    uint8_t* const r = store().record;
    int8_t newest = -1;
    uint16_t newest_seq = 0;
    uint8_t bad = 0;
    for (uint8_t i = 0; i < 2; ++i) {
        const bool blank = ee_read(slot_address(i), r, kRecordSize) == 0xFF;
        const RecordStatus status = check_record(r, blank);
        const uint16_t seq = record_seq(r);
        // slot 0's bit moves to bit 0 as slot 1's comes in at bit 1; LSR in asm: the compiler shifts the
        // byte as a 16-bit int (5 instructions)
        asm("lsr %0" : "+r"(bad));
        if (status != RecordStatus::ok && status != RecordStatus::blank) bad |= 2;
        if (status == RecordStatus::ok && (newest < 0 || seq_newer(seq, newest_seq))) {  // newest_slot()
            newest = int8_t(i);
            newest_seq = seq;
            st.seq[i] = seq;
        }
    }
    st.newest = newest;
    st.bad = bad;
    return newest_seq;
}
}  // namespace

bool store_load(ParamSet& p, StoreState& st) {
    scan(st);
    if (st.newest < 0) return false;
    // the set straight from the EEPROM: the newest slot is never the one a running save writes
    ee_read(slot_address(uint8_t(st.newest)) + kRecordHeader, reinterpret_cast<uint8_t*>(p.v), sizeof p.v);
    return true;
}

bool store_save_begin(const ParamSet& p) {
    Store& s = store();
    if (s.state != Save::idle) return false;
    StoreState st;
    s.seq = uint16_t(scan(st) + 1);
    s.slot = save_slot(st.newest);
    encode_record(p, s.seq, s.record);
    s.state = Save::pending;
    return true;
}

bool store_busy() { return g_store.state != Save::idle; }

bool store_service(bool& ok, uint8_t& slot, uint16_t& seq) {
    Store& s = g_store;
    if (s.state == Save::pending) {
        // refused while the event log writes
        if (ee_begin(slot_address(s.slot), s.record, kRecordSize, reinterpret_cast<uint8_t&>(s.state)))
            s.state = Save::writing;
        return false;
    }
    if (s.state != Save::written) return false;
    s.state = Save::idle;
    // read back: the newest valid record must now be this save's (its seq is new: only the slot written
    // can hold it)
    StoreState st;
    ok = scan(st) == s.seq;
    slot = s.slot;
    seq = s.seq;
    return true;
}
