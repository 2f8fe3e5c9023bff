// Runs the AVR bench image in simavr: prints cycles per controller update and flash bytes of each law
// (a benchmark: numbers, not assertions), and checks that every AVR output equals the host build's
// output for the same inputs (exit status 1 on any difference). Usage: bench_controllers [image.elf]
#include <simavr/sim_avr.h>
#include <simavr/sim_elf.h>
#include <simavr/sim_io.h>

#include <algorithm>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "bench_protocol.hpp"
#include "pscontrol/controller.hpp"
#include "pssim/elf_firmware.hpp"

namespace {

const char* const kLawNames[] = {"ps", "euler-pi", "euler-pid", "bilinear-pi", "bilinear-pid"};

struct Step {
    int16_t w = 0, y = 0, u = 0;
    uint64_t cycles = 0;
};

struct CaseRecord {
    uint16_t configure_status = 0;
    uint64_t configure_cycles = 0;
    std::vector<Step> steps;
};

struct Capture {
    avr_t* avr = nullptr;
    std::vector<CaseRecord> cases;
    uint64_t mark = 0, calibration = 0;
    Step pending;
    bool done = false;
};

uint16_t debug_value(avr_t* avr) {
    return uint16_t(avr->data[bench::kGpior1] | (avr->data[bench::kGpior2] << 8));
}

void on_gpior0(avr_t* avr, avr_io_addr_t addr, uint8_t v, void* param) {
    auto* cap = static_cast<Capture*>(param);
    avr->data[addr] = v;
    const uint16_t value = debug_value(avr);
    switch (v) {
        case bench::tag_calibrate_start:
        case bench::tag_configure_start:
        case bench::tag_update_start: cap->mark = avr->cycle; break;
        case bench::tag_calibrate_end: cap->calibration = avr->cycle - cap->mark; break;
        case bench::tag_configure_end:
            cap->cases.back().configure_cycles = avr->cycle - cap->mark - cap->calibration;
            cap->cases.back().configure_status = value;
            break;
        case bench::tag_update_end: cap->pending.cycles = avr->cycle - cap->mark - cap->calibration; break;
        case bench::tag_w: cap->pending.w = int16_t(value); break;
        case bench::tag_y: cap->pending.y = int16_t(value); break;
        case bench::tag_u:
            cap->pending.u = int16_t(value);
            cap->cases.back().steps.push_back(cap->pending);
            break;
        case bench::tag_case: cap->cases.emplace_back(); break;
        case bench::tag_done: cap->done = true; break;
        default: break;
    }
}

// The host build of the same controller, fed the same inputs.
template <class Ctl>
int count_mismatches(const bench::Case& c, const CaseRecord& rec) {
    Ctl ctl;
    if (uint16_t(ctl.configure(c.params)) != rec.configure_status) return 1;
    ctl.set_limits(0, 1024);
    ctl.set_mode(pscontrol::Mode::automatic);
    int bad = 0;
    for (const Step& s : rec.steps)
        if (ctl.update(s.w, s.y) != s.u) ++bad;
    return bad;
}

int mismatches(const bench::Case& c, const CaseRecord& rec) {
    using namespace pscontrol;
    switch (c.law) {
        case bench::ps: return count_mismatches<PsController>(c, rec);
        case bench::euler_pi: return count_mismatches<EulerPi>(c, rec);
        case bench::euler_pid: return count_mismatches<EulerPid>(c, rec);
        case bench::bilinear_pi: return count_mismatches<BilinearPi>(c, rec);
        default: return count_mismatches<BilinearPid>(c, rec);
    }
}

// Flash bytes of the library in this image, by job, from avr-nm's symbol sizes. All five laws share
// one Controller, so the control code is one figure, not five.
std::map<std::string, unsigned> flash_bytes(const std::string& elf) {
    std::map<std::string, unsigned> out;
    const std::string cmd = "avr-nm -C -S --size-sort '" + elf + "' 2>/dev/null";
    std::unique_ptr<FILE, int (*)(FILE*)> p(popen(cmd.c_str(), "r"), pclose);
    if (!p) return out;
    char line[512];
    while (std::fgets(line, sizeof line, p.get())) {
        unsigned addr = 0, size = 0;
        char type = 0;
        int used = 0;
        if (std::sscanf(line, "%x %x %c %n", &addr, &size, &type, &used) < 3 || type == 'd' || type == 'D' ||
            type == 'b' || type == 'B')
            continue;
        const std::string name = line + used;
        const bool lib = name.find("pscontrol::") != std::string::npos;
        const bool design = name.find("design") != std::string::npos || name.find("check") != std::string::npos ||
                            name.find("::term(") != std::string::npos || name.find("::mix(") != std::string::npos ||
                            name.find("kMix") != std::string::npos ||
                            name.find("configure") != std::string::npos || name.find("set_coefficients") != std::string::npos;
        if (lib) out[design ? "parameter conversion (design, check, configure)" : "control (update, limits, modes)"] += size;
        if (name.find("__udivmod64") != std::string::npos || name.find("__udivdi3") != std::string::npos)
            out["parameter conversion (design, check, configure)"] += size;
        if (name.find("__mul") != std::string::npos || name.find("__umul") != std::string::npos)
            out["libgcc multiply helpers"] += size;
    }
    return out;
}

}  // namespace

// simavr's own chatter ("Loaded N .text ...") below warnings is dropped; warnings and errors stay.
void quiet_logger(avr_t*, const int level, const char* format, va_list ap) {
    if (level <= LOG_WARNING) std::vfprintf(stderr, format, ap);
}

int main(int argc, char** argv) {
    avr_global_logger_set(quiet_logger);
    const std::string elf = argc > 1 ? argv[1] : BENCH_ELF;
    avr_t* avr = avr_make_mcu_by_name("atmega88");
    avr_init(avr);
    pssim::ElfFirmware image(*avr);
    if (image.read(elf.c_str()) != 0) {
        std::fprintf(stderr, "bench_controllers: cannot read %s\n", elf.c_str());
        return 2;
    }
    avr->frequency = 8000000;
    avr->log = LOG_WARNING;
    avr_load_firmware(avr, &image.get());
    Capture cap;
    cap.avr = avr;
    avr_register_io_write(avr, bench::kGpior0, on_gpior0, &cap);
    const uint64_t limit = 400ull * 1000 * 1000;  // 50 simulated seconds: far more than needed
    while (!cap.done && avr->cycle < limit) {
        const int state = avr_run(avr);
        if (state == cpu_Done || state == cpu_Crashed) break;
    }
    if (!cap.done || cap.cases.size() != bench::kCaseCount) {
        std::fprintf(stderr, "bench_controllers: the image did not finish (%zu cases)\n", cap.cases.size());
        return 2;
    }

    const auto flash = flash_bytes(elf);
    std::printf("Controller update on the ATmega88 (avr-g++ -Os, simavr cycles; marker overhead %llu subtracted)\n",
                (unsigned long long)cap.calibration);
    std::printf("%-13s %7s %7s %7s %7s %11s %17s\n", "law", "updates", "min", "mean", "max", "us@8MHz max",
                "configure max cy");
    int bad = 0;
    for (int law = 0; law < bench::law_count; ++law) {
        uint64_t mn = ~0ull, mx = 0, sum = 0, n = 0, conf = 0;
        for (uint8_t i = 0; i < bench::kCaseCount; ++i) {
            if (bench::kCases[i].law != law) continue;
            const CaseRecord& rec = cap.cases[i];
            bad += mismatches(bench::kCases[i], rec);
            conf = std::max(conf, rec.configure_cycles);
            for (const Step& s : rec.steps) {
                mn = std::min(mn, s.cycles);
                mx = std::max(mx, s.cycles);
                sum += s.cycles;
                ++n;
            }
        }
        std::printf("%-13s %7llu %7llu %7.1f %7llu %11.1f %17llu\n", kLawNames[law], (unsigned long long)n,
                    (unsigned long long)mn, double(sum) / n, (unsigned long long)mx, mx / 8.0,
                    (unsigned long long)conf);
    }
    std::printf("\nFlash bytes of lib/pscontrol in this image (all five laws share them):\n");
    for (const auto& f : flash) std::printf("  %-50s %5u\n", f.first.c_str(), f.second);
    // Without LTO (a plain -Os compile of controller.cpp): the one kernel every law runs, and the rest.
    if (std::FILE* f = std::fopen((elf.substr(0, elf.find_last_of('/')) + "/controller_laws.sizes.txt").c_str(), "r")) {
        unsigned kernel = 0, rest = 0;
        char line[512];
        while (std::fgets(line, sizeof line, f)) {
            unsigned addr = 0, size = 0;
            char type = 0;
            int used = 0;
            if (std::sscanf(line, "%u %u %c %n", &addr, &size, &type, &used) < 3 || (type != 'T' && type != 't')) continue;
            (std::string(line + used).find("::update(") != std::string::npos ? kernel : rest) += size;
        }
        std::fclose(f);
        std::printf("Without LTO: update (the kernel of all five laws, modes, tracking, clamp) %u bytes, limits/modes/"
                    "configure %u\n", kernel, rest);
    }
    std::printf("AVR vs host outputs: %s (%d mismatching updates)\n", bad ? "DIFFERENT" : "identical", bad);
    return bad ? 1 : 0;
}
