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

// Both slots decoded; a (b) holds slot A's (B's) set when it is valid (they may be the same scratch).
StoreState scan(ParamSet& a, ParamSet& b) {
    StoreState st;
    for (uint8_t i = 0; i < 2; ++i) {
        uint8_t r[kRecordSize];
        st.seq[i] = 0;
        ee_read(kSlotAddress[i], r, kRecordSize);
        st.slot[i] = decode_record(r, i ? b : a, st.seq[i]);
    }
    st.newest = newest_slot(st.slot[0], st.seq[0], st.slot[1], st.seq[1]);
    return st;
}
}  // namespace

bool store_load(ParamSet& p, StoreState& st) {
    ParamSet q[2];
    st = scan(q[0], q[1]);
    if (st.newest < 0) return false;
    p = q[st.newest];
    return true;
}

bool store_save_begin(const ParamSet& p) {
    Store& s = g_store;
    if (s.state != Save::idle) return false;
    ParamSet scratch;
    const StoreState st = scan(scratch, scratch);
    s.slot = save_slot(st.newest);
    s.seq = st.newest < 0 ? 1 : uint16_t(st.seq[st.newest] + 1);
    encode_record(p, s.seq, s.record);
    s.state = Save::pending;
    return true;
}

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
    ParamSet scratch;
    const StoreState st = scan(scratch, scratch);
    ok = st.slot[s.slot] == RecordStatus::ok && st.seq[s.slot] == s.seq;
    slot = s.slot;
    seq = s.seq;
    return true;
}
