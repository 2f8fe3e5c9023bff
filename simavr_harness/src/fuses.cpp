#include "pssim/fuses.hpp"

#include <cstdlib>
#include <sstream>
#include <vector>

#include "pssim/simulator.hpp"

namespace pssim {

Fuses documented_fuses(const std::string& mcu) {
    if (mcu == "atmega328p") return Fuses{0xE2, 0xDC, 0xFD, 0xEF};
    return Fuses{0xE2, 0xDD, 0xFC, 0xEF};  // atmega88, atmega168: docs/bootloader.md
}

Fuses parse_fuses(const std::string& spec) {
    const std::string usage = "--fuses " + spec + ": expected four hex bytes L,H,E,LOCK (e.g. E2,DD,FC,EF)";
    std::vector<uint8_t> b;
    std::stringstream ss(spec);
    for (std::string x; std::getline(ss, x, ',');) {
        std::string digits = x;
        if (digits.size() > 2 && digits[0] == '0' && (digits[1] == 'x' || digits[1] == 'X')) digits = digits.substr(2);
        if (digits.empty() || digits.size() > 2) throw InputError(usage + ", not '" + x + "'");
        char* end = nullptr;
        const long v = std::strtol(digits.c_str(), &end, 16);
        if (*end) throw InputError(usage + ", not '" + x + "'");
        b.push_back(uint8_t(v));
    }
    // getline drops a trailing empty field: "E2,DD,FC," must not pass as three bytes plus nothing
    if (b.size() != 4 || spec.empty() || spec.back() == ',') throw InputError(usage);
    return Fuses{b[0], b[1], b[2], b[3]};
}

int fuse_byte_for_z(const Fuses& f, uint16_t z) {
    switch (z) {  // datasheet (ATmega48/88/168) "Reading the Fuse and Lock Bits from Software"
        case 0: return f.low;
        case 1: return f.lock;
        case 2: return f.extended;
        case 3: return f.high;
        default: return -1;
    }
}

}  // namespace pssim
