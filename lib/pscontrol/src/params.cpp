#include "pscontrol/params.hpp"

#include "pscontrol/flash_data.hpp"

namespace pscontrol {

namespace {
// In flash on the AVR (see status_text's comment); "\0"-separated in Status order.
const char kStatusText[] PSC_FLASH =
    "ok\0kr out of range\0ti out of range\0td out of range\0tv out of range\0limits invalid\0"
    "gain too high for fixed point\0unstable recursion\0coefficients invalid\0";
}  // namespace

const char* status_text(Status s) {
    const char* p = kStatusText;
    for (uint8_t i = uint8_t(s); i; --i)
        while (psc_flash_byte(p++)) {
        }
    return p;
}

Status check_ranges(const ControllerParams& p) {
    if (p.kp_milli > kKpMilliMax) return Status::kp_out_of_range;
    if (p.ti_ms > kTiMsMax) return Status::ti_out_of_range;
    if (p.td_ms > kTdMsMax) return Status::td_out_of_range;
    if (p.ts_ms < kTsMsMin || p.ts_ms > kTsMsMax) return Status::ts_out_of_range;
    return Status::ok;
}

}  // namespace pscontrol
