// The data records of an Intel HEX text that a parser has already accepted (so every line is a valid
// record): byte addresses with their values, in file order, as 64-bit numbers so that an address
// record plus an offset beyond 32 bits shows. For the fuzz targets' independent checks only.
#pragma once
#include <cstdint>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

inline std::vector<std::pair<uint64_t, uint8_t>> hex_data_bytes(const std::string& text) {
    std::vector<std::pair<uint64_t, uint8_t>> out;
    std::istringstream in(text);
    uint64_t base = 0;
    auto nib = [](char c) { return c <= '9' ? c - '0' : (c | 0x20) - 'a' + 10; };
    for (std::string l; std::getline(in, l);) {
        while (!l.empty() && (l.back() == '\r' || l.back() == ' ' || l.back() == '\t')) l.pop_back();
        if (l.size() < 11 || l[0] != ':') continue;
        std::vector<uint8_t> b;
        for (size_t i = 1; i + 1 < l.size(); i += 2) b.push_back(uint8_t(nib(l[i]) << 4 | nib(l[i + 1])));
        const unsigned type = b[3], addr = unsigned(b[1]) << 8 | b[2];
        if (type == 0)
            for (unsigned i = 0; i < b[0]; ++i) out.emplace_back(base + addr + i, b[4 + i]);
        else if (type == 2) base = uint64_t(b[4] << 8 | b[5]) << 4;
        else if (type == 4) base = uint64_t(b[4] << 8 | b[5]) << 16;
        else if (type == 1) break;
    }
    return out;
}
