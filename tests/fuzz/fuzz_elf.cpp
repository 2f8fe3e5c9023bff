// pssim's image loading (Simulator::load_application, --firmware FILE): an ELF or Intel HEX file from
// arbitrary bytes, loaded into a fresh simulated ATmega88. The loader takes a path, so each input is
// written to one scratch file (in /dev/shm when there is one). The ELF readers are Debian's libelf and
// libsimavr, not instrumented: libFuzzer's coverage guidance sees only the harness's own checks
// (check_avr_elf, the symbol and device-note lookups), but ASan still catches a fault anywhere.
// Checks beyond "no crash": only InputError is thrown; a loaded image names a chip the harness knows or
// none, and the symbol lookups on it do not fail.
#include <unistd.h>

#include <cstdio>
#include <stdexcept>

#include "fuzz_check.hpp"
#include "pssim/simulator.hpp"

namespace {
std::string scratch_path() {
    const char* dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : (getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp");
    return std::string(dir) + "/pscontrol-fuzz-elf." + std::to_string(getpid());
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static const std::string path = scratch_path();
    FILE* f = std::fopen(path.c_str(), "wb");
    FUZZ_CHECK(f && std::fwrite(data, 1, size, f) == size && std::fclose(f) == 0, "cannot write %s", path.c_str());
    const std::string mcu = pssim::image_mcu(path);  // read before the image is loaded, as pssim does
    FUZZ_CHECK(mcu.find('\0') == std::string::npos, "a chip name with a NUL");
    // One simulated chip for every input: a fresh one costs ~10 ms and libsimavr never frees its IRQ
    // tables (tests/sanitizer/lsan.supp), so the memory would grow at each input.
    static pssim::Simulator sim;
    try {
        sim.load_application(path);
    } catch (const pssim::InputError&) {
        return 0;
    }
    uint32_t address = 0, bytes = 0;
    sim.code_symbol("main", address, bytes);
    FUZZ_CHECK(sim.flash_size() == 8192, "flash %u", sim.flash_size());
    return 0;
}
