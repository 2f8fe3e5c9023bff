#include "pscontrol/params.hpp"

namespace pscontrol {

const char* status_text(Status s) {
    switch (s) {
        case Status::ok: return "ok";
        case Status::kp_out_of_range: return "kr out of range";
        case Status::ti_out_of_range: return "ti out of range";
        case Status::td_out_of_range: return "td out of range";
        case Status::ts_out_of_range: return "tv out of range";
        case Status::limits_invalid: return "limits invalid";
        case Status::gain_too_high: return "gain too high for fixed point";
        case Status::unstable_recursion: return "unstable recursion";
        case Status::coefficients_invalid: return "coefficients invalid";
    }
    return "unknown";
}

Status check_ranges(const ControllerParams& p) {
    if (p.kp_milli > kKpMilliMax) return Status::kp_out_of_range;
    if (p.ti_ms > kTiMsMax) return Status::ti_out_of_range;
    if (p.td_ms > kTdMsMax) return Status::td_out_of_range;
    if (p.ts_ms < kTsMsMin || p.ts_ms > kTsMsMax) return Status::ts_out_of_range;
    return Status::ok;
}

}  // namespace pscontrol
