#include "store.hpp"

#include "ee_writer.hpp"

using namespace pscontrol;

namespace {
uint8_t g_record[kRecordSize];
bool g_busy, g_writing;
uint8_t g_slot;
uint16_t g_seq;
}  // namespace

StoreState store_scan() {
    StoreState st;
    for (uint8_t i = 0; i < 2; ++i) {
        uint8_t b[kRecordSize];
        ParamSet p;
        st.seq[i] = 0;
        ee_read(kSlotAddress[i], b, kRecordSize);
        st.slot[i] = decode_record(b, p, st.seq[i]);
    }
    st.newest = newest_slot(st.slot[0], st.seq[0], st.slot[1], st.seq[1]);
    return st;
}

bool store_load(ParamSet& p, StoreState& st) {
    st = store_scan();
    if (st.newest < 0) return false;
    uint8_t b[kRecordSize];
    uint16_t seq;
    ee_read(kSlotAddress[st.newest], b, kRecordSize);
    return decode_record(b, p, seq) == RecordStatus::ok;
}

bool store_save_begin(const ParamSet& p) {
    if (g_busy) return false;
    const StoreState st = store_scan();
    g_slot = save_slot(st.newest);
    g_seq = st.newest < 0 ? 1 : uint16_t(st.seq[st.newest] + 1);
    encode_record(p, g_seq, g_record);
    g_busy = true;
    g_writing = false;
    return true;
}

bool store_busy() { return g_busy; }

bool store_service(bool& ok, uint8_t& slot, uint16_t& seq) {
    if (!g_busy) return false;
    if (!g_writing) {
        if (!ee_begin(kSlotAddress[g_slot], g_record, kRecordSize)) return false;  // the event log writes
        g_writing = true;
    }
    if (!ee_service()) return false;
    g_busy = g_writing = false;
    // read back: the record must decode as written
    uint8_t b[kRecordSize];
    ParamSet p;
    uint16_t s = 0;
    ee_read(kSlotAddress[g_slot], b, kRecordSize);
    ok = decode_record(b, p, s) == RecordStatus::ok && s == g_seq;
    slot = g_slot;
    seq = g_seq;
    return true;
}
