// The golden trace of an upload through psboot: pssim's scenario language sends text lines only, so
// this driver plays avrdude -c arduino's STK500 exchange (tests/support/stk500_client.hpp) in
// simulated time and records the board with pssim's GoldenRecorder (docs/testing.md).
// Usage: golden_upload --golden FILE | --golden-check FILE   (exit 0 same, 2 bad input, 4 a difference)
#include <cstdio>
#include <cstring>
#include <string>

#include "pssim/board.hpp"
#include "pssim/golden_trace.hpp"
#include "stk500_client.hpp"

namespace {

constexpr const char* kDriver = "golden_upload";

pssim::GoldenHeader default_header() {
    pssim::GoldenHeader h;
    h.add("driver", kDriver);
    h.add("firmware", "-");
    h.add("bootloader", "fw/psboot.elf");
    h.add("mcu", "atmega88");
    h.add("upload", "fw/pscontrol.hex");
    h.add("page", "64");
    return h;
}

// sync, write, verify, leave, then the application's start: the same steps as bench_upload.
int run(const pssim::GoldenHeader& h, const std::vector<std::string>* recorded, const std::string& file) {
    const std::string boot = pssim::path_from(h.get("bootloader"), BUILD_DIR);
    const auto image = stk::read_hex(pssim::path_from(h.get("upload"), BUILD_DIR));
    const uint16_t page = uint16_t(std::stoi(h.get("page", "64")));
    pssim::Board board(pssim::BoardOptions{"", boot, "", false, h.get("mcu")});
    pssim::GoldenRecorder rec(board, {boot});
    if (recorded) rec.expect(*recorded);
    stk::Client client(board);
    board.start();
    const bool ok = client.begin() && client.write_flash(image, page) && client.verify_flash(image, page) && client.end();
    board.sim().run_for(0.5);  // the application starts and greets
    rec.finish();
    if (!ok) std::fprintf(stderr, "%s: the upload failed (the trace shows where)\n", kDriver);
    if (recorded) {
        if (const auto m = rec.mismatch()) {
            std::fprintf(stderr, "%s: golden-check %s", kDriver, pssim::describe(*m, file, board.sim().frequency()).c_str());
            return 4;
        }
        std::fprintf(stderr, "%s: golden-check %s: %zu events identical\n", kDriver, file.c_str(), recorded->size());
        return 0;
    }
    pssim::write_golden(file, h, rec.events());
    std::fprintf(stderr, "%s: golden trace %s: %zu events\n", kDriver, file.c_str(), rec.events().size());
    return ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 3 || (std::strcmp(argv[1], "--golden") != 0 && std::strcmp(argv[1], "--golden-check") != 0)) {
        std::fprintf(stderr, "usage: %s --golden FILE | --golden-check FILE\n", kDriver);
        return 2;
    }
    const std::string file = argv[2];
    try {
        if (std::strcmp(argv[1], "--golden") == 0) return run(default_header(), nullptr, file);
        const pssim::GoldenFile g = pssim::read_golden(file);
        if (g.header.get("driver") != kDriver)
            throw pssim::InputError(file + ": recorded by '" + g.header.get("driver") + "', not " + kDriver);
        return run(g.header, &g.events, file);
    } catch (const pssim::InputError& e) {
        std::fprintf(stderr, "%s: %s\n", kDriver, e.what());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s: %s\n", kDriver, e.what());
        return 2;
    }
}
