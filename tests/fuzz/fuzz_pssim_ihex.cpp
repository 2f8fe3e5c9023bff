// pssim's Intel HEX loader (simavr_harness/src/ihex.cpp), which takes a path: each input is written to
// one scratch file (in /dev/shm when there is one) and read from there.
// Checks beyond "no crash": only InputError is thrown; the chunks of an accepted image are the image's
// flash bytes (below avr-objcopy's EEPROM space 0x810000), each inside the 8 KB flash, in file order,
// none empty, adjacent ones merged; and psctl's reader, the one `psctl flash` uses, accepts the same image.
#include <unistd.h>

#include <cstdio>
#include <stdexcept>

#include "fuzz_check.hpp"
#include "hex_image.hpp"
#include "hex_records.hpp"
#include "pssim/ihex.hpp"
#include "pssim/simulator.hpp"

namespace {
constexpr uint32_t kFlash = 8192;
std::string scratch_path() {
    const char* dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : (getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp");
    return std::string(dir) + "/pscontrol-fuzz-ihex." + std::to_string(getpid()) + ".hex";
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static const std::string path = scratch_path();
    FILE* f = std::fopen(path.c_str(), "wb");
    FUZZ_CHECK(f && std::fwrite(data, 1, size, f) == size && std::fclose(f) == 0, "cannot write %s", path.c_str());
    std::vector<pssim::HexChunk> chunks;
    try {
        chunks = pssim::read_intel_hex(path, kFlash);
    } catch (const pssim::InputError&) {
        return 0;
    }
    const std::string text = fuzz_text(data, size);
    std::vector<std::pair<uint64_t, uint8_t>> flash;
    for (const auto& b : hex_data_bytes(text))
        if (b.first < 0x810000) flash.push_back(b);
    size_t i = 0;
    for (size_t c = 0; c < chunks.size(); ++c) {
        const auto& ch = chunks[c];
        FUZZ_CHECK(!ch.data.empty() && ch.address + ch.data.size() <= kFlash, "chunk at 0x%X, %zu bytes", ch.address,
                   ch.data.size());
        if (c) FUZZ_CHECK(chunks[c - 1].address + chunks[c - 1].data.size() != ch.address, "adjacent chunks not merged");
        for (size_t k = 0; k < ch.data.size(); ++k, ++i)
            FUZZ_CHECK(i < flash.size() && flash[i].first == ch.address + k && flash[i].second == ch.data[k],
                       "chunk byte 0x%zX is not the records' byte %zu", ch.address + k, i);
    }
    FUZZ_CHECK(i == flash.size(), "%zu flash bytes in the records, %zu in the chunks", flash.size(), i);
    try {
        psctl::parse_intel_hex(text, "f");
    } catch (const std::invalid_argument& e) {
        FUZZ_CHECK(false, "pssim loads an image psctl refuses: %s", e.what());
    }
    return 0;
}
