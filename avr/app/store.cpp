#include "store.hpp"

#include "ee_writer.hpp"

using namespace pscontrol;

namespace {
enum class Save : uint8_t { idle, pending, writing };
struct Store {
    uint8_t record[kRecordSize];  // the record being saved
    Save state;
    uint8_t slot;
    uint16_t seq;
} g_store;

// Slot i decoded; p (and seq) written only when it is valid.
RecordStatus read_slot(uint8_t i, ParamSet& p, uint16_t& seq) {
    uint8_t r[kRecordSize];
    ee_read(kSlotAddress[i], r, kRecordSize);
    return decode_record(r, p, seq);
}

// Both slots' status and sequence numbers (their sets go to a scratch copy: the AVR's stack is small).
StoreState scan() {
    StoreState st;
    ParamSet scratch;
    for (uint8_t i = 0; i < 2; ++i) {
        st.seq[i] = 0;
        st.slot[i] = read_slot(i, scratch, st.seq[i]);
    }
    st.newest = newest_slot(st.slot[0], st.seq[0], st.slot[1], st.seq[1]);
    return st;
}
}  // namespace

bool store_load(ParamSet& p, StoreState& st) {
    st = scan();
    uint16_t seq;  // the newest slot is never the one a running save writes: it reads as scanned
    return st.newest >= 0 && read_slot(uint8_t(st.newest), p, seq) == RecordStatus::ok;
}

bool store_save_begin(const ParamSet& p) {
    Store& s = g_store;
    if (s.state != Save::idle) return false;
    const StoreState st = scan();
    s.slot = save_slot(st.newest);
    s.seq = st.newest < 0 ? 1 : uint16_t(st.seq[st.newest] + 1);
    encode_record(p, s.seq, s.record);
    s.state = Save::pending;
    return true;
}

bool store_busy() { return g_store.state != Save::idle; }

bool store_service(bool& ok, uint8_t& slot, uint16_t& seq) {
    Store& s = g_store;
    if (s.state == Save::idle) return false;
    if (s.state == Save::pending) {
        if (!ee_begin(kSlotAddress[s.slot], s.record, kRecordSize)) return false;  // the event log writes
        s.state = Save::writing;
    }
    if (!ee_service()) return false;
    s.state = Save::idle;
    // read back: the record must decode as written
    const StoreState st = scan();
    ok = st.slot[s.slot] == RecordStatus::ok && st.seq[s.slot] == s.seq;
    slot = s.slot;
    seq = s.seq;
    return true;
}
