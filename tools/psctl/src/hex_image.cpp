#include "hex_image.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace psctl {
namespace {

#include "boot_parts.inc"

std::string hex_text(uint32_t v) {
    char b[16];
    std::snprintf(b, sizeof b, "0x%04X", unsigned(v));
    return b;
}

int hex_digit(char c) {
    if (c >= '0' && c <= '9') return c - '0';
    c = char(std::tolower(static_cast<unsigned char>(c)));
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    return -1;
}

}  // namespace

AppArea app_area(const std::string& part) {
    std::string p;
    for (char c : part) p += char(std::tolower(static_cast<unsigned char>(c)));
    if (p.rfind("atmega", 0) == 0) p = "m" + p.substr(6);  // avrdude's short names: m168, m88, m328p
    std::string known;
    for (const auto& b : kBootParts) {
        const std::string mcu = b.mcu, short_name = "m" + mcu.substr(6);
        if (p == short_name) return {mcu, b.flash_bytes, b.flash_bytes - kBootBytes - b.page_bytes};
        known += (known.empty() ? "" : ", ") + short_name;
    }
    throw std::invalid_argument("--part " + part + ": psboot is not built for it (one of: " + known + ")");
}

HexSummary parse_intel_hex(const std::string& text, const std::string& origin) {
    HexSummary s;
    uint32_t base = 0;
    bool ended = false, any = false;
    std::istringstream in(text);
    std::string l;
    for (int n = 1; std::getline(in, l); ++n) {
        const std::string where = origin + ":" + std::to_string(n) + ": ";
        while (!l.empty() && (l.back() == '\r' || l.back() == ' ' || l.back() == '\t')) l.pop_back();
        if (l.empty()) continue;
        if (ended) throw std::invalid_argument(where + "data after the end record");
        if (l[0] != ':') throw std::invalid_argument(where + "not an Intel HEX record (no ':')");
        if (l.size() < 11 || l.size() % 2 == 0) throw std::invalid_argument(where + "truncated record");
        std::vector<uint8_t> b;
        for (size_t i = 1; i + 1 < l.size(); i += 2) {
            const int hi = hex_digit(l[i]), lo = hex_digit(l[i + 1]);
            if (hi < 0 || lo < 0) throw std::invalid_argument(where + "not a hex digit");
            b.push_back(uint8_t(hi << 4 | lo));
        }
        const unsigned count = b[0], addr = unsigned(b[1]) << 8 | b[2], type = b[3];
        if (b.size() != count + 5u)
            throw std::invalid_argument(where + "the record says " + std::to_string(count) + " data bytes, has " +
                                        std::to_string(int(b.size()) - 5));
        unsigned sum = 0;
        for (uint8_t x : b) sum += x;
        if (sum % 256) {
            const unsigned want = (256 - (sum - b.back()) % 256) % 256;
            char msg[64];
            std::snprintf(msg, sizeof msg, "bad checksum (0x%02X, the data give 0x%02X)", b.back(), want);
            throw std::invalid_argument(where + msg);
        }
        switch (type) {
            case 0:
                if (count) {
                    // in 64 bits: base + addr + count can pass 2^32, and [lowest, end) would then wrap round
                    // and hide the record from the application-area check (found by tests/fuzz)
                    if (uint64_t(base) + addr + count > 0xFFFFFFFFull)
                        throw std::invalid_argument(where + "data beyond the 32-bit address space");
                    const uint32_t a = base + addr;
                    s.lowest = any ? std::min(s.lowest, a) : a;
                    s.end = std::max(s.end, a + count);
                    s.data_bytes += count;
                    for (unsigned i = 0; i < count; ++i) {
                        const uint32_t at = a + i;
                        uint16_t& w = at < 2 ? s.word0 : s.word1;
                        if (at < 4) w = uint16_t(at % 2 ? (w & 0x00FF) | b[4 + i] << 8 : (w & 0xFF00) | b[4 + i]);
                    }
                    any = true;
                }
                break;
            case 1: ended = true; break;
            case 2:
            case 4:
                if (count != 2) throw std::invalid_argument(where + "an extended address record needs 2 bytes");
                base = (uint32_t(b[4]) << 8 | b[5]) << (type == 2 ? 4 : 16);
                break;
            case 3:
            case 5: break;  // a start address: avrdude ignores it
            default: throw std::invalid_argument(where + "unknown record type " + std::to_string(type));
        }
    }
    if (!ended) throw std::invalid_argument(origin + ": no end record (:00000001FF): a truncated file?");
    if (!any) throw std::invalid_argument(origin + ": no data in the image");
    return s;
}

HexSummary check_application_hex(const std::string& path, const AppArea& area) {
    struct stat st {};
    if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
        throw std::invalid_argument(path + ": is a directory, not an Intel HEX image");
    std::ifstream f(path);
    if (!f) throw std::invalid_argument(path + ": cannot read the image");
    std::ostringstream text;
    text << f.rdbuf();
    const HexSummary s = parse_intel_hex(text.str(), path);
    if (s.end > area.app_limit)
        throw std::invalid_argument(path + ": the image reaches " + hex_text(s.end - 1) + ", past the application area of the " +
                                    area.mcu + " (0x0000 .. " + hex_text(area.app_limit - 1) +
                                    ": the boot section and the validity record's page lie above; psboot would refuse it)");
    if (s.lowest != 0)
        throw std::invalid_argument(path + ": the image starts at " + hex_text(s.lowest) +
                                    ", not 0: not an application (the reset vector is at 0)");
    // AVR instructions: jmp 1001 010k kkkk 110k (two words), rjmp 1100 kkkk kkkk kkkk
    auto is_jmp = [](uint16_t w) { return (w & 0xFE0E) == 0x940C; };
    auto is_rjmp = [](uint16_t w) { return (w & 0xF000) == 0xC000; };
    const bool big = area.flash_bytes > 8192;
    if (big && is_rjmp(s.word0) && is_rjmp(s.word1))
        throw std::invalid_argument(path + ": built for another chip: 1-word (rjmp) interrupt vectors, as on an 8 KB "
                                    "ATmega88; the " + area.mcu + "'s are 2-word jmp (build it with -mmcu=" + area.mcu +
                                    ", or give the right --part)");
    if (!big && is_jmp(s.word0))
        throw std::invalid_argument(path + ": built for another chip: its reset vector is a jmp, which the " + area.mcu +
                                    " does not have (built for an ATmega168? give the right --part)");
    return s;
}

}  // namespace psctl
