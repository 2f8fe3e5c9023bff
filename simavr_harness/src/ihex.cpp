#include "pssim/ihex.hpp"

#include <cstdio>
#include <fstream>

#include "pssim/simulator.hpp"

namespace pssim {

namespace {

constexpr uint32_t kEepromSpace = 0x810000;  // avr-objcopy's offset of .eeprom

int hex_digit(char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    return -1;
}

std::string hex32(uint32_t v) {
    char b[16];
    std::snprintf(b, sizeof b, "0x%X", v);
    return b;
}

}  // namespace

std::vector<HexChunk> read_intel_hex(const std::string& path, uint32_t flash_size) {
    std::ifstream f(path, std::ios::binary);
    if (!f) throw InputError(path + ": cannot open");
    std::vector<HexChunk> chunks;
    uint32_t base = 0;  // from type 02 (segment << 4) or 04 (upper 16 bits)
    bool eof = false;
    int n = 0;
    for (std::string line; std::getline(f, line);) {
        ++n;
        const std::string where = path + ":" + std::to_string(n) + ": ";
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (line.empty()) continue;
        if (eof) throw InputError(where + "data after the end-of-file record");
        if (line[0] != ':') throw InputError(where + "not an Intel HEX record (no ':')");
        if (line.size() < 11 || (line.size() - 1) % 2) throw InputError(where + "record too short or odd length");
        std::vector<uint8_t> rec;
        for (size_t i = 1; i < line.size(); i += 2) {
            const int hi = hex_digit(line[i]), lo = hex_digit(line[i + 1]);
            if (hi < 0 || lo < 0) throw InputError(where + "'" + line.substr(i, 2) + "' is not a hex byte");
            rec.push_back(uint8_t(hi * 16 + lo));
        }
        const size_t count = rec[0];
        if (rec.size() != count + 5)
            throw InputError(where + "byte count " + std::to_string(count) + " does not match the record's " +
                             std::to_string(rec.size() - 5) + " data bytes");
        uint8_t sum = 0;
        for (uint8_t b : rec) sum = uint8_t(sum + b);
        if (sum != 0) throw InputError(where + "checksum error (the record's bytes sum to " + hex32(sum) + ", not 0)");
        const uint32_t offset = uint32_t(rec[1] << 8 | rec[2]);
        const uint8_t type = rec[3];
        const uint8_t* data = rec.data() + 4;
        switch (type) {
            case 0x00: {
                const uint32_t at = base + offset;
                if (at >= kEepromSpace) break;  // EEPROM contents: not flash
                if (at + count > flash_size)
                    throw InputError(where + "data at " + hex32(at) + ".." + hex32(at + uint32_t(count) - 1) +
                                     " beyond the " + std::to_string(flash_size / 1024) + " KB flash");
                if (!chunks.empty() && chunks.back().address + chunks.back().data.size() == at)
                    chunks.back().data.insert(chunks.back().data.end(), data, data + count);
                else if (count)
                    chunks.push_back({at, std::vector<uint8_t>(data, data + count)});
                break;
            }
            case 0x01:
                if (count) throw InputError(where + "end-of-file record with data");
                eof = true;
                break;
            case 0x02:
            case 0x04:
                if (count != 2) throw InputError(where + "address record needs 2 data bytes");
                base = type == 0x02 ? uint32_t(data[0] << 8 | data[1]) << 4 : uint32_t(data[0] << 8 | data[1]) << 16;
                break;
            case 0x03:
            case 0x05:  // start address (avr-objcopy writes 03): nothing to load
                if (count != 4) throw InputError(where + "start address record needs 4 data bytes");
                break;
            default:
                throw InputError(where + "unknown record type " + hex32(type));
        }
    }
    if (f.bad()) throw InputError(path + ": read error");
    if (!eof) throw InputError(path + ": no end-of-file record (a truncated file?)");
    if (chunks.empty()) throw InputError(path + ": no flash data");
    return chunks;
}

}  // namespace pssim
