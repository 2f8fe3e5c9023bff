// An STK500v1 client inside the harness: the byte sequence avrdude 7.1 -c arduino sends, at the line rate
// of the harness UART, in simulated time. Exact and repeatable where avrdude over the pty runs in wall
// time: used by the bootloader tests that need a precise instant (a power cut inside a page write) and by
// the upload-time benchmark. The real avrdude is tested over the pty (tests/sim/avrdude_*.sh).
#pragma once
#include <simavr/sim_avr.h>
#include <simavr/sim_hex.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "pssim/board.hpp"

namespace stk {

constexpr uint8_t kInSync = 0x14, kOk = 0x10, kEop = 0x20;

// The flash bytes of an Intel HEX file from address 0 (gaps 0xFF), as avrdude would write them.
inline std::vector<uint8_t> read_hex(const std::string& path) {
    ihex_chunk_p chunks = nullptr;
    const int n = read_ihex_chunks(path.c_str(), &chunks);
    if (n <= 0) throw std::runtime_error(path + ": not an Intel HEX file");
    std::vector<uint8_t> image;
    for (int i = 0; i < n; ++i) {
        const uint32_t end = chunks[i].baseaddr + chunks[i].size;
        if (image.size() < end) image.resize(end, 0xFF);
        std::copy(chunks[i].data, chunks[i].data + chunks[i].size, image.begin() + chunks[i].baseaddr);
    }
    free_ihex_chunks(chunks);
    return image;
}

class Client {
public:
    explicit Client(pssim::Board& b) : board_(b) {
        board_.uart().on_byte([this](uint64_t, uint8_t v) { rx_.push_back(v); });
    }

    // Sends the bytes, then runs until `expect` bytes came back or `timeout_s` simulated seconds passed.
    std::vector<uint8_t> transact(const std::vector<uint8_t>& bytes, size_t expect, double timeout_s = 0.5) {
        rx_.clear();
        board_.uart().send(std::string(bytes.begin(), bytes.end()), board_.sim().time());
        const double deadline = board_.sim().time() + timeout_s;
        while (rx_.size() < expect && board_.sim().time() < deadline && !stopped_)
            if (!board_.sim().run_for(0.0005)) break;
        return rx_;
    }
    bool in_sync_ok(const std::vector<uint8_t>& bytes, size_t values = 0, std::vector<uint8_t>* out = nullptr) {
        const auto r = transact(bytes, values + 2);
        if (r.size() != values + 2 || r.front() != kInSync || r.back() != kOk) return false;
        if (out) out->assign(r.begin() + 1, r.end() - 1);
        return true;
    }

    // avrdude's start: sync (10 attempts), parameters, device, programming mode, chip erase.
    bool begin() {
        bool sync = false;
        for (int attempt = 0; attempt < 10 && !sync; ++attempt) sync = in_sync_ok({0x30, kEop});
        if (!sync) return false;
        std::vector<uint8_t> dev(22, 0);
        dev[0] = 0x42;
        dev[21] = kEop;
        return in_sync_ok({0x41, 0x81, kEop}, 1) && in_sync_ok({0x41, 0x82, kEop}, 1) && in_sync_ok(dev) &&
               in_sync_ok({0x45, 0x05, 0x04, 0xD7, 0xC2, 0x00, kEop}) && in_sync_ok({0x50, kEop}) &&
               in_sync_ok({0x56, 0xAC, 0x80, 0x00, 0x00, kEop}, 1);
    }
    bool load_address(uint32_t byte_address) {
        const uint32_t w = byte_address / 2;
        return in_sync_ok({0x55, uint8_t(w), uint8_t(w >> 8), kEop});
    }
    bool program_page(char memory, uint32_t address, const uint8_t* data, uint16_t n) {
        if (!load_address(address)) return false;
        std::vector<uint8_t> cmd{0x64, uint8_t(n >> 8), uint8_t(n), uint8_t(memory)};
        cmd.insert(cmd.end(), data, data + n);
        cmd.push_back(kEop);
        return in_sync_ok(cmd);
    }
    // Page by page as avrdude does (the last page short); false at the first refusal.
    bool write_flash(const std::vector<uint8_t>& image, uint16_t page) {
        for (uint32_t a = 0; a < image.size(); a += page)
            if (!program_page('F', a, image.data() + a, uint16_t(std::min<size_t>(page, image.size() - a)))) return false;
        return true;
    }
    bool read(char memory, uint32_t address, uint16_t n, std::vector<uint8_t>& out) {
        return load_address(address) && in_sync_ok({0x74, uint8_t(n >> 8), uint8_t(n), uint8_t(memory), kEop}, n, &out);
    }
    bool verify_flash(const std::vector<uint8_t>& image, uint16_t page) {
        for (uint32_t a = 0; a < image.size(); a += page) {
            const uint16_t n = uint16_t(std::min<size_t>(page, image.size() - a));
            std::vector<uint8_t> back;
            if (!read('F', a, n, back) || !std::equal(back.begin(), back.end(), image.begin() + a)) return false;
        }
        return true;
    }
    bool end() { return in_sync_ok({0x51, kEop}); }

    // Stops transact() at once (from an instruction hook, e.g. to cut the power at an exact instant).
    void stop() { stopped_ = true; board_.sim().request_stop(); }
    void resume() { stopped_ = false; }
    const std::vector<uint8_t>& received() const { return rx_; }

private:
    pssim::Board& board_;
    std::vector<uint8_t> rx_;
    bool stopped_ = false;
};

}  // namespace stk
