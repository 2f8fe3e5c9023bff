// psctl's parameter file (`psctl params push`, `psctl eeprom-image`): parse_params on arbitrary text.
// Checks beyond "no crash": only std::invalid_argument is thrown, every message line names the file and
// a line; an accepted file has each parameter once, each value in range and printed as the firmware
// prints it; the file psctl writes for those values (format_param_file) reads back to the same values.
#include <set>
#include <stdexcept>
#include <string>

#include "fuzz_check.hpp"
#include "param_file.hpp"

using namespace pscontrol;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string text = fuzz_text(data, size);
    std::vector<psctl::ParamEntry> entries;
    try {
        entries = psctl::parse_params(text, "f");
    } catch (const std::invalid_argument& e) {
        const std::string msg = e.what();
        FUZZ_CHECK(!msg.empty(), "an empty message");
        for (size_t at = 0; at != std::string::npos && at < msg.size();) {
            FUZZ_CHECK(msg.compare(at, 2, "f:") == 0 && msg[at + 2] >= '1' && msg[at + 2] <= '9',
                       "a message line without FILE:LINE: '%s'", msg.c_str() + at);
            const size_t nl = msg.find('\n', at);
            at = nl == std::string::npos ? nl : nl + 1;
        }
        return 0;
    }
    std::set<int> ids;
    std::vector<std::pair<ParamId, std::string>> values;
    for (const auto& e : entries) {
        FUZZ_CHECK(uint8_t(e.id) < kParamCount && ids.insert(int(e.id)).second, "parameter %u twice", unsigned(e.id));
        FUZZ_CHECK(param_in_range(e.id, e.raw), "%s = %d out of range", param_name(e.id), e.raw);
        FUZZ_CHECK(e.text == psctl::param_text(e.id, e.raw), "%s: text '%s' for %d", param_name(e.id), e.text.c_str(), e.raw);
        int32_t raw = -1;
        FUZZ_CHECK(parse_param(e.id, e.text.c_str(), raw) == ParseResult::ok && raw == e.raw, "%s: '%s' -> %d, not %d",
                   param_name(e.id), e.text.c_str(), raw, e.raw);
        values.emplace_back(e.id, e.text);
    }
    const std::string written = psctl::format_param_file(values, "# fuzz\n");
    const auto again = psctl::parse_params(written, "written");  // throws (and so fails) if psctl cannot read its own
    FUZZ_CHECK(again.size() == entries.size(), "%zu entries read back as %zu", entries.size(), again.size());
    for (size_t i = 0; i < again.size(); ++i)
        FUZZ_CHECK(again[i].id == entries[i].id && again[i].raw == entries[i].raw, "entry %zu read back differently", i);
    return 0;
}
