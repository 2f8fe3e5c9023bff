#include "soak_ring.hpp"

#include <algorithm>

using namespace pscontrol;

namespace pssoak {

RingCheck check_ring(const std::vector<uint8_t>& ee, int torn_address) {
    RingCheck rc;
    for (uint8_t i = 0; i < kEventRingEntries; ++i) {
        const uint16_t at = uint16_t(kEventRingAddress + i * kEventEntrySize);
        const uint8_t* b = &ee[at];
        Event e;
        if (decode_event(b, e)) {
            if (uint8_t(e.seq % kEventRingEntries) != i) {
                rc.problem = "entry " + std::to_string(i) + " holds seq " + std::to_string(e.seq) + " (its place is " +
                             std::to_string(e.seq % kEventRingEntries) + ")";
                return rc;
            }
            rc.entries.push_back(e);
            continue;
        }
        if (std::all_of(b, b + kEventEntrySize, [](uint8_t x) { return x == 0xFF; })) continue;
        if (torn_address >= at && torn_address < at + kEventEntrySize) {
            ++rc.torn;
            continue;
        }
        rc.problem = "entry " + std::to_string(i) + " is neither blank nor valid and no power cut tore it";
        return rc;
    }
    // oldest first: seqs wrap at 2^16, and the ring holds < 32 consecutive ones, so sort by the distance
    // from the newest
    if (rc.entries.empty()) return rc;
    uint16_t newest = rc.entries[0].seq;
    for (const Event& e : rc.entries)
        if (seq_newer(e.seq, newest)) newest = e.seq;
    std::sort(rc.entries.begin(), rc.entries.end(),
              [newest](const Event& a, const Event& b) { return uint16_t(newest - a.seq) > uint16_t(newest - b.seq); });
    const uint16_t oldest = rc.entries.front().seq;
    const int span = uint16_t(newest - oldest) + 1;
    if (span > kEventRingEntries) {
        rc.problem = "seqs " + std::to_string(oldest) + " .. " + std::to_string(newest) + " span more than the ring";
        return rc;
    }
    // consecutive: a gap only where the torn entry is
    const int missing = span - int(rc.entries.size());
    if (missing > rc.torn) {
        rc.problem = "seqs " + std::to_string(oldest) + " .. " + std::to_string(newest) + " with " +
                     std::to_string(missing) + " missing (torn: " + std::to_string(rc.torn) + ")";
    }
    return rc;
}

bool newest_record(const std::vector<uint8_t>& ee, ParamSet& p, uint16_t& seq) {
    ParamSet s[2];
    uint16_t q[2] = {0, 0};
    RecordStatus st[2];
    for (uint8_t i = 0; i < 2; ++i) st[i] = decode_record(&ee[slot_address(i)], s[i], q[i]);
    const int8_t n = newest_slot(st[0], q[0], st[1], q[1]);
    if (n < 0) return false;
    p = s[n];
    seq = q[n];
    return true;
}

}  // namespace pssoak
