#include "pssim/simulator.hpp"

#include "fuse_reads.hpp"
#include "pssim/elf_firmware.hpp"
#include "pssim/ihex.hpp"

#include <simavr/avr_uart.h>
#include <simavr/sim_avr.h>
#include <simavr/sim_elf.h>
#include <simavr/sim_hex.h>
#include <simavr/sim_io.h>
#include <simavr/sim_cycle_timers.h>

#include <fcntl.h>
#include <gelf.h>
#include <libelf.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <initializer_list>
#include <thread>

namespace pssim {

namespace {

// simavr's messages: warnings and errors to stderr (the default level hides them), chatter dropped.
void logger(avr_t* avr, const int level, const char* format, va_list ap) {
    if (level > LOG_WARNING) return;
    // simavr warns when SPMEN expires without an SPM; after BLBSET | SPMEN that is a fuse or lock read,
    // which is how the hardware works (BLBSET is still set then: simavr clears SPMEN only)
    if (avr && std::strstr(format, "SPM not received")) {
        const DeviceFacts d = device_facts(avr);
        if (avr->data[d.spmcsr] & d.blbset) return;
    }
    std::fputs("simavr: ", stderr);
    std::vfprintf(stderr, format, ap);
}

void no_sleep(avr_t*, avr_cycle_count_t) {}  // sleeping is fast-forwarded, never throttled

double wall_seconds() {
    using namespace std::chrono;
    return duration<double>(steady_clock::now().time_since_epoch()).count();
}

bool is_elf(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    if (!f) throw InputError(path + ": cannot open");
    char m[4] = {};
    f.read(m, 4);
    return f.gcount() == 4 && std::memcmp(m, "\x7f" "ELF", 4) == 0;
}

// What libsimavr 1.6's elf_read_firmware takes on trust (tests/fuzz/fuzz_elf found each one: a NULL
// dereference or a division by zero inside it): every section name readable, through the header's own
// e_shstrndx; the sections it copies (.text .data .eeprom .fuse .lock .bss) with data, and their bytes in
// the file; .lock only with .fuse (it copies .lock from .fuse's data); every symbol table with 16-byte
// entries and every symbol's name readable. "" if the ELF is fine, else what is wrong.
std::string elf_reader_problem(Elf* e, const GElf_Ehdr& h) {
    size_t shstrndx = 0;
    if (elf_getshdrstrndx(e, &shstrndx) != 0 || shstrndx != h.e_shstrndx) return "its section names are unreadable";
    bool fuse = false, lock = false;
    for (Elf_Scn* scn = nullptr; (scn = elf_nextscn(e, scn)) != nullptr;) {
        GElf_Shdr sh;
        if (!gelf_getshdr(scn, &sh)) return "a section header is unreadable";
        const char* nm = elf_strptr(e, shstrndx, sh.sh_name);
        if (!nm) return "a section name is unreadable";
        const std::string name = nm;
        // simavr's .mmcu section (avr_mcu_section.h) would set the clock, the supply and VCD trace files
        // that pssim sets itself (--vcd), and its reader trusts every length in it
        if (name == ".mmcu") return "it has a simavr .mmcu section, which pssim does not take";
        fuse = fuse || name == ".fuse";
        lock = lock || name == ".lock";
        const bool copied = name == ".text" || name == ".data" || name == ".eeprom" || name == ".fuse" || name == ".lock";
        if (!copied && name != ".bss" && sh.sh_type != SHT_SYMTAB) continue;
        Elf_Data* d = elf_getdata(scn, nullptr);
        if (!d || (copied && d->d_size && !d->d_buf)) return "section " + name + " has no readable contents";
        if (sh.sh_type != SHT_SYMTAB) continue;
        if (sh.sh_entsize != sizeof(Elf32_Sym)) return "symbol table " + name + " has entries of the wrong size";
        for (size_t i = 0; i < sh.sh_size / sh.sh_entsize; ++i) {
            GElf_Sym sym;
            if (!gelf_getsym(d, int(i), &sym) || !elf_strptr(e, sh.sh_link, sym.st_name))
                return "symbol " + std::to_string(i) + " of " + name + " is unreadable";
        }
    }
    if (lock && !fuse) return "it has a .lock section without a .fuse section";
    return "";
}

// An ELF for the AVR: 32-bit, little-endian, e_machine EM_AVR (83), that libsimavr's reader can take
// (elf_reader_problem); InputError otherwise.
void check_avr_elf(const std::string& path) {
    if (elf_version(EV_CURRENT) == EV_NONE) throw std::runtime_error("libelf: version mismatch");
    const int fd = ::open(path.c_str(), O_RDONLY);
    if (fd < 0) throw InputError(path + ": cannot open");
    std::string problem;
    Elf* e = elf_begin(fd, ELF_C_READ, nullptr);
    GElf_Ehdr h;
    if (!e || elf_kind(e) != ELF_K_ELF || !gelf_getehdr(e, &h)) {
        problem = "not a readable ELF file";
    } else if (h.e_ident[EI_CLASS] != ELFCLASS32 || h.e_ident[EI_DATA] != ELFDATA2LSB || h.e_machine != EM_AVR) {
        problem = "not an AVR image (ELF " + std::string(h.e_ident[EI_CLASS] == ELFCLASS64 ? "64" : "32") +
                  "-bit for machine " + std::to_string(h.e_machine) + "; an AVR ELF is 32-bit, machine 83)";
    } else if (const std::string p = elf_reader_problem(e, h); !p.empty()) {
        problem = "not an AVR image libsimavr can read: " + p;
    }
    if (e) elf_end(e);
    ::close(fd);
    if (!problem.empty()) throw InputError(path + ": " + problem);
}

// The value (and size) of a symbol in an ELF file (simavr's own list has code symbols only); 0 if absent.
uint32_t elf_symbol(const std::string& path, const char* name, uint32_t* size = nullptr) {
    if (elf_version(EV_CURRENT) == EV_NONE) return 0;
    const int fd = ::open(path.c_str(), O_RDONLY);
    if (fd < 0) return 0;
    uint32_t value = 0;
    if (Elf* e = elf_begin(fd, ELF_C_READ, nullptr)) {
        for (Elf_Scn* scn = nullptr; (scn = elf_nextscn(e, scn)) != nullptr && !value;) {
            GElf_Shdr sh;
            if (!gelf_getshdr(scn, &sh) || sh.sh_type != SHT_SYMTAB) continue;
            Elf_Data* d = elf_getdata(scn, nullptr);
            const size_t n = sh.sh_entsize ? sh.sh_size / sh.sh_entsize : 0;
            for (size_t i = 0; i < n; ++i) {
                GElf_Sym sym;
                if (!gelf_getsym(d, int(i), &sym)) continue;
                const char* nm = elf_strptr(e, sh.sh_link, sym.st_name);
                if (nm && std::strcmp(nm, name) == 0) {
                    value = uint32_t(sym.st_value);
                    if (size) *size = uint32_t(sym.st_size);
                    break;
                }
            }
        }
        elf_end(e);
    }
    ::close(fd);
    return value;
}

}  // namespace

// A one-shot callback on simavr's cycle timers; re-armed after every reset (simavr drops its cycle
// timers in avr_reset, including the watchdog's).
struct Simulator::Timer {
    Simulator* sim;
    uint64_t at;  // absolute cycle
    std::function<void()> fn;
    bool alive = true;

    static avr_cycle_count_t fire(avr_t*, avr_cycle_count_t, void* param) {
        auto* t = static_cast<Timer*>(param);
        if (t->alive) {
            t->alive = false;
            auto fn = std::move(t->fn);  // the callback may add timers; it never outlives its Timer
            fn();
        }
        return 0;
    }
    void arm() {
        if (!alive) return;
        avr_t* avr = sim->avr_;
        avr_cycle_timer_cancel(avr, fire, this);
        const uint64_t now = avr->cycle;
        avr_cycle_timer_register(avr, at > now ? at - now : 1, fire, this);
    }
};

// An I/O module of our own whose reset() simavr calls inside every avr_reset (power-on, external,
// watchdog): the place to re-arm our cycle timers and re-apply the UART flags.
struct Simulator::ResetHook {
    avr_io_t io;  // first member: simavr hands back &io
    Simulator* sim;
    static void on_reset(avr_io_t* io) {
        Simulator* s = reinterpret_cast<ResetHook*>(io)->sim;
        uint32_t f = 0;
        avr_ioctl(s->avr_, AVR_IOCTL_UART_SET_FLAGS('0'), &f);
        for (auto& t : s->timers_) t->arm();
        s->arm_chunk_bound();
        for (auto& fn : s->reset_listeners_) fn();
    }
};

std::string image_mcu(const std::string& path) {
    // avr-gcc records the device in the note .note.gnu.avr.deviceinfo (flash/RAM/EEPROM sizes and a
    // string table holding the -mmcu name); a HEX file carries nothing.
    if (path.empty() || !is_elf(path) || elf_version(EV_CURRENT) == EV_NONE) return "";
    const int fd = ::open(path.c_str(), O_RDONLY);
    if (fd < 0) return "";
    std::string mcu;
    if (Elf* e = elf_begin(fd, ELF_C_READ, nullptr)) {
        size_t shstrndx = 0;
        elf_getshdrstrndx(e, &shstrndx);
        for (Elf_Scn* scn = nullptr; (scn = elf_nextscn(e, scn)) != nullptr && mcu.empty();) {
            GElf_Shdr sh;
            if (!gelf_getshdr(scn, &sh)) continue;
            const char* nm = elf_strptr(e, shstrndx, sh.sh_name);
            if (!nm || std::strcmp(nm, ".note.gnu.avr.deviceinfo") != 0) continue;
            Elf_Data* d = elf_getdata(scn, nullptr);
            if (!d || !d->d_buf) continue;
            const std::string bytes(static_cast<const char*>(d->d_buf), d->d_size);
            const size_t at = bytes.find("at", 16);  // past the note header and "AVR"
            if (at != std::string::npos) mcu = bytes.c_str() + at;
        }
        elf_end(e);
    }
    ::close(fd);
    return mcu;
}

std::string resolve_mcu(const std::string& requested, const std::string& application, const std::string& bootloader) {
    if (!requested.empty()) return requested;
    std::string m = image_mcu(application);
    if (m.empty()) m = image_mcu(bootloader);
    return m.empty() ? kProductMcu : m;
}

Simulator::Simulator(uint32_t frequency_hz, const std::string& mcu) : frequency_(frequency_hz) {
    avr_global_logger_set(logger);
    if (mcu != "atmega88" && mcu != "atmega168" && mcu != "atmega328p")
        throw InputError("--mcu " + mcu + ": the harness knows atmega88 (and atmega168, atmega328p)");
    avr_ = avr_make_mcu_by_name(mcu.c_str());
    if (!avr_) throw std::runtime_error("libsimavr has no " + mcu + " core");
    avr_init(avr_);
    device_ = device_facts(avr_);
    device_.mcu = mcu;  // simavr names some cores differently ("atmega328" for the atmega328p)
    avr_->frequency = frequency_;
    avr_->vcc = avr_->avcc = avr_->aref = 5000;  // mV; simavr would silently use 3.3 V
    avr_->log = LOG_WARNING;
    avr_->sleep = no_sleep;
    uint32_t flags = 0;  // no POLL_SLEEP (2000x slower polling), no STDIO echo
    avr_ioctl(avr_, AVR_IOCTL_UART_SET_FLAGS('0'), &flags);

    hook_ = std::make_unique<ResetHook>();
    std::memset(&hook_->io, 0, sizeof hook_->io);
    hook_->io.kind = "pssim-reset-hook";
    hook_->io.reset = ResetHook::on_reset;
    hook_->sim = this;
    avr_register_io(avr_, &hook_->io);

    fuses_ = documented_fuses(mcu);
    fuse_reads_ = std::make_unique<FuseReads>(*this);
}

Simulator::~Simulator() {
    for (auto& t : timers_) t->alive = false;
    avr_terminate(avr_);  // frees the AVR; our hook's io has no dealloc, so it is ours to free
}

void Simulator::load_image(const std::string& path, bool bootloader) {
    if (is_elf(path)) {
        check_avr_elf(path);  // libsimavr's reader crashes on some ELFs for other machines (/bin/ls)
        const auto image = std::make_unique<ElfFirmware>(*avr_);  // a few KB: not on the stack
        elf_firmware_t& fw = image->get();
        if (image->read(path.c_str()) != 0 || fw.flashsize == 0)
            throw InputError(path + ": not a readable AVR ELF image");
        if (bootloader && fw.flashbase == 0)
            throw InputError(path + ": bootloader ELF loads at 0 (no __vectors symbol in the boot section); "
                                    "give the .hex instead");
        // (not base + size > flash: a base near 2^32 wraps that sum; tests/fuzz/fuzz_elf, SIGSEGV in memcpy)
        if (fw.flashbase > flash_size() || fw.flashsize > flash_size() - fw.flashbase)
            throw InputError(path + ": image larger than the " + std::to_string(flash_size() / 1024) + " KB flash");
        // avr_load_firmware copies .eeprom and .fuse without a bound (tests/fuzz/fuzz_elf: a 651-byte .eeprom)
        if (fw.eesize > avr_->e2end + 1u || fw.fusesize > sizeof avr_->fuse)
            throw InputError(path + ": its .eeprom (" + std::to_string(fw.eesize) + " B) or .fuse (" +
                             std::to_string(fw.fusesize) + " B) section is larger than the chip's");
        avr_load_firmware(avr_, &fw);
        avr_->frequency = frequency_;  // an .mmcu section must not change the clock we run at
        avr_->vcc = avr_->avcc = avr_->aref = 5000;
        if (bootloader) boot_address_ = fw.flashbase;
        if (!bootloader) {
            // the stack may grow down to _end, the end of .data, .bss and .noinit
            const uint32_t end = elf_symbol(path, "_end");
            bss_end_ = end ? uint16_t(end & 0xFFFF) : uint16_t(device_.sram_start + fw.datasize + fw.bsssize);
        }
        return;
    }
    // every record checked before a byte is loaded (simavr's reader loads a file with bad checksums)
    const std::vector<HexChunk> chunks = read_intel_hex(path, flash_size());
    uint32_t lowest = 0xFFFFFFFF;
    for (const HexChunk& c : chunks) {
        avr_loadcode(avr_, const_cast<uint8_t*>(c.data.data()), uint32_t(c.data.size()), c.address);
        lowest = std::min(lowest, c.address);
    }
    if (bootloader) {
        if (lowest == 0) throw InputError(path + ": bootloader image starts at 0, not in the boot section");
        boot_address_ = lowest;
    }
}

void Simulator::load_application(const std::string& path) {
    load_image(path, false);
    app_path_ = path;
}

bool Simulator::code_symbol(const std::string& name, uint32_t& address, uint32_t& size) const {
    if (app_path_.empty() || !is_elf(app_path_)) return false;
    size = 0;
    address = elf_symbol(app_path_, name.c_str(), &size);
    return address != 0 || size != 0;
}
void Simulator::load_bootloader(const std::string& path) { load_image(path, true); }

void Simulator::power_on() {
    avr_reset(avr_);
    for (uint32_t a = device_.sram_start; a <= device_.ramend; ++a) avr_->data[a] = kSramPattern;
    avr_->data[device_.mcusr] = device_.porf;
    avr_->reset_pc = boot_address_;
    avr_->pc = boot_address_;
    lowest_sp_ = 0xFFFF;
}

void Simulator::external_reset() {
    avr_reset(avr_);
    avr_->data[device_.mcusr] = device_.extrf;
    avr_->reset_pc = boot_address_;
    avr_->pc = boot_address_;
}

uint64_t Simulator::cycles() const { return avr_->cycle; }
uint32_t Simulator::flash_size() const { return uint32_t(avr_->flashend) + 1; }
double Simulator::time() const { return cycles_to_seconds(avr_->cycle); }
uint8_t Simulator::data(uint16_t addr) const { return avr_->data[addr]; }

bool Simulator::stopped() const { return avr_->state == cpu_Done || avr_->state == cpu_Crashed; }

std::string Simulator::state_name() const {
    switch (avr_->state) {
        case cpu_Done: return "done (cli; sleep or end of program)";
        case cpu_Crashed: return "crashed";
        case cpu_Sleeping: return "sleeping";
        default: return "running";
    }
}

void Simulator::warn(const std::string& w) {
    for (const auto& x : warnings_)
        if (x == w) return;
    warnings_.push_back(w);
    std::fprintf(stderr, "pssim: warning: %s\n", w.c_str());
}

namespace {
constexpr avr_cycle_count_t kChunkCycles = 1000;
avr_cycle_count_t chunk_bound(avr_t*, avr_cycle_count_t when, void*) { return when + kChunkCycles; }
}  // namespace

void Simulator::arm_chunk_bound() {
    avr_cycle_timer_cancel(avr_, chunk_bound, this);
    avr_cycle_timer_register(avr_, kChunkCycles, chunk_bound, this);
}

void Simulator::at_cycle(uint64_t cycle, std::function<void()> fn) {
    // fired timers are dead (simavr has dropped them): drop them too, or a long run keeps every one
    if (timers_.size() >= 256)
        timers_.erase(std::remove_if(timers_.begin(), timers_.end(), [](const std::unique_ptr<Timer>& x) { return !x->alive; }),
                      timers_.end());
    auto t = std::make_unique<Timer>();
    t->sim = this;
    t->at = cycle;
    t->fn = std::move(fn);
    t->arm();
    timers_.push_back(std::move(t));
}

// Called after every avr_run (at most 1000 cycles): simavr itself lets the stack run through I/O space
// and the registers without a word, so this catches any stack that stays too low for a while (a deep
// call chain, a runaway recursion); a dip shorter than a chunk can slip through, and the painted
// high-water mark is the exact figure. A prologue writes SPH and SPL in two instructions, so a single
// reading can be inconsistent: a value counts only when three consecutive readings agree.
void Simulator::watch_stack() {
    const uint16_t sp = uint16_t(avr_->data[device_.spl] | (avr_->data[device_.sph] << 8));
    if (bss_end_ && sp < device_.sram_start && overflow_reported_) {
        // Into I/O space and the registers: simavr would go on and, once SP wraps, write outside its
        // own memory. Stop the AVR here.
        warn("stack overflow reached I/O space: the simulation is stopped");
        avr_->state = cpu_Crashed;
    }
    if (sp >= lowest_sp_) {
        low_readings_ = 0;
        return;
    }
    if (++low_readings_ < 3) return;
    lowest_sp_ = sp;
    low_readings_ = 0;
    if (bss_end_ && sp < bss_end_ && !overflow_reported_) {  // below SRAM too: into I/O space
        overflow_reported_ = true;
        char buf[128];
        std::snprintf(buf, sizeof buf, "stack overflow: SP = 0x%03x below the end of .bss 0x%03x at %.6f s", sp,
                      bss_end_, time());
        warn(buf);
    }
}

StackReport Simulator::stack_report() const {
    StackReport r;
    r.bss_end = bss_end_;
    r.lowest_sp = lowest_sp_;
    r.overflowed = overflow_reported_;
    r.ramend = device_.ramend;
    uint32_t a = bss_end_ ? bss_end_ : device_.sram_start;
    while (a <= device_.ramend && avr_->data[a] == kSramPattern) ++a;
    r.high_water = uint16_t(a);
    return r;
}

void Simulator::pace() {
    if (realtime_speed_ <= 0) return;
    if (wall_start_ < 0) {
        wall_start_ = wall_seconds();
        cycle_start_ = avr_->cycle;
    }
    const double sim_elapsed = cycles_to_seconds(avr_->cycle - cycle_start_) / realtime_speed_;
    const double ahead = sim_elapsed - (wall_seconds() - wall_start_);
    if (ahead > 0.002) std::this_thread::sleep_for(std::chrono::duration<double>(ahead));
}

bool Simulator::run_until_cycle(uint64_t cycle) {
    stop_requested_ = false;
    // fired timers are dropped here, outside any callback, so a long run does not keep thousands
    timers_.erase(std::remove_if(timers_.begin(), timers_.end(), [](const auto& t) { return !t->alive; }),
                  timers_.end());
    uint64_t since_pace = 0;
    while (avr_->cycle < cycle && !stop_requested_) {
        const uint64_t left = cycle - avr_->cycle;
        // up to 1000 cycles per avr_run (2.6x faster than one instruction per call); one instruction
        // per call while profiling, and once the stack is within 32 bytes of .bss (so that a runaway
        // stack is caught before simavr lets SP wrap around)
        const uint16_t sp = uint16_t(avr_->data[device_.spl] | (avr_->data[device_.sph] << 8));
        const bool close = bss_end_ && sp < bss_end_ + 32;
        // right after SPMCSR = BLBSET | SPMEN: one instruction at a time, an LPM reads a fuse byte
        const bool fuse_window = fuse_reads_->window_open();
        avr_->run_cycle_limit = (instruction_hook_ || close || fuse_window) ? 1 : (left < 1000 ? left : 1000);
        const bool fuse_lpm = fuse_window && fuse_reads_->before_step();
        const uint64_t before = avr_->cycle;
        const uint32_t pc = avr_->pc;
        const int state = avr_run(avr_);
        if (fuse_lpm) fuse_reads_->after_step();
        watch_stack();
        if (instruction_hook_) instruction_hook_(pc, avr_->cycle - before);
        if (avr_->state == cpu_Crashed) return false;
        if (state == cpu_Done || state == cpu_Crashed) return false;
        since_pace += avr_->cycle - before;
        if (realtime_speed_ > 0 && since_pace > frequency_ / 1000) {
            pace();
            since_pace = 0;
        }
    }
    return true;
}

bool Simulator::run_until(double t_s) { return run_until_cycle(seconds_to_cycles(t_s)); }

}  // namespace pssim
