// psctl's Intel HEX reader (`psctl flash` checks an image with it before it resets the board):
// parse_intel_hex on arbitrary text.
// Checks beyond "no crash": only std::invalid_argument is thrown; an accepted image's summary is true of
// its records, read again independently: every data byte lies in [lowest, end) (which `psctl flash`
// compares with the application area), data_bytes counts them, and the first two words are the last
// values written to bytes 0..3.
#include <stdexcept>

#include "fuzz_check.hpp"
#include "hex_image.hpp"
#include "hex_records.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string text = fuzz_text(data, size);
    psctl::HexSummary s;
    try {
        s = psctl::parse_intel_hex(text, "f");
    } catch (const std::invalid_argument&) {
        return 0;
    }
    const auto bytes = hex_data_bytes(text);
    FUZZ_CHECK(!bytes.empty() && s.data_bytes == bytes.size(), "data_bytes %u, the records hold %zu", s.data_bytes,
               bytes.size());
    uint16_t w[2] = {0xFFFF, 0xFFFF};
    for (const auto& [at, v] : bytes) {
        FUZZ_CHECK(at >= s.lowest && at < s.end, "a data byte at 0x%llX outside [0x%X, 0x%X)", (unsigned long long)at,
                   s.lowest, s.end);
        if (at < 4) w[at / 2] = uint16_t(at % 2 ? (w[at / 2] & 0x00FF) | v << 8 : (w[at / 2] & 0xFF00) | v);
    }
    FUZZ_CHECK(s.word0 == w[0] && s.word1 == w[1], "reset vector words %04X %04X, the records %04X %04X", s.word0,
               s.word1, w[0], w[1]);
    return 0;
}
