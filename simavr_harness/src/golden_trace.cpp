#include "pssim/golden_trace.hpp"

#include <cxxabi.h>
#include <fcntl.h>
#include <gelf.h>
#include <libelf.h>
#include <simavr/avr_uart.h>
#include <simavr/sim_avr.h>
#include <simavr/sim_io.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace pssim {

namespace {

constexpr const char* kMagic = "# pssim golden trace 1";
constexpr uint16_t kEecr = 0x3F, kOcr1al = 0x88, kOcr1ah = 0x89;
// A UART line ends at '\n', after 64 bytes, or when the next byte is later than this (about 4 frames
// at 38400 baud): the bytes of one burst stay on one line, a pause starts the next.
constexpr uint64_t kUartPause = 8000;
constexpr size_t kUartMaxBytes = 64;
// The firmware writes OCR1A twice within a few cycles (simavr 1.6 ignores a high-byte-only change,
// docs/simulation.md): writes this close are one duty change.
constexpr uint64_t kOcrMerge = 32;

std::string escape(const std::string& bytes) {
    std::string s = "\"";
    char buf[8];
    for (unsigned char c : bytes) {
        if (c == '\n') s += "\\n";
        else if (c == '\r') s += "\\r";
        else if (c == '"' || c == '\\') s += '\\', s += char(c);
        else if (c >= 0x20 && c < 0x7F) s += char(c);
        else std::snprintf(buf, sizeof buf, "\\x%02x", c), s += buf;
    }
    return s + "\"";
}

uint64_t fnv1a(const uint8_t* p, size_t n) {
    uint64_t h = 1469598103934665603ull;
    for (size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
    return h;
}

std::string hex64(uint64_t v) {
    char buf[20];
    std::snprintf(buf, sizeof buf, "%016" PRIx64, v);
    return buf;
}

struct Symbol {
    uint32_t lo, hi;
    std::string name;
};

std::string demangle(const char* name) {
    int status = 0;
    char* d = abi::__cxa_demangle(name, nullptr, nullptr, &status);
    std::string s = status == 0 && d ? d : name;
    std::free(d);
    return s;
}

// The function symbols (STT_FUNC with a size) of an AVR ELF; nothing for HEX files or unreadable ones.
void read_functions(const std::string& path, std::vector<Symbol>& out) {
    if (path.empty() || elf_version(EV_CURRENT) == EV_NONE) return;
    const int fd = ::open(path.c_str(), O_RDONLY);
    if (fd < 0) return;
    if (Elf* e = elf_begin(fd, ELF_C_READ, nullptr)) {
        if (elf_kind(e) == ELF_K_ELF)
            for (Elf_Scn* scn = nullptr; (scn = elf_nextscn(e, scn)) != nullptr;) {
                GElf_Shdr sh;
                if (!gelf_getshdr(scn, &sh) || sh.sh_type != SHT_SYMTAB) continue;
                Elf_Data* d = elf_getdata(scn, nullptr);
                const size_t n = sh.sh_entsize ? sh.sh_size / sh.sh_entsize : 0;
                for (size_t i = 0; d && i < n; ++i) {
                    GElf_Sym s;
                    if (!gelf_getsym(d, int(i), &s) || GELF_ST_TYPE(s.st_info) != STT_FUNC || s.st_size == 0) continue;
                    const char* name = elf_strptr(e, sh.sh_link, s.st_name);
                    if (name) out.push_back({uint32_t(s.st_value), uint32_t(s.st_value + s.st_size), demangle(name)});
                }
            }
        elf_end(e);
    }
    ::close(fd);
}

uint64_t leading_cycle(const std::string& line) { return std::strtoull(line.c_str(), nullptr, 10); }

}  // namespace

std::string GoldenHeader::get(const std::string& key, const std::string& fallback) const {
    for (const auto& f : fields)
        if (f.first == key) return f.second;
    return fallback;
}

std::vector<std::string> GoldenHeader::all(const std::string& key) const {
    std::vector<std::string> v;
    for (const auto& f : fields)
        if (f.first == key) v.push_back(f.second);
    return v;
}

GoldenFile read_golden(const std::string& path) {
    std::ifstream f(path);
    if (!f) throw InputError(path + ": cannot read the golden trace");
    GoldenFile g;
    std::string line;
    size_t n = 0;
    while (std::getline(f, line)) {
        ++n;
        if (n == 1) {
            if (line != kMagic) throw InputError(path + ":1: not a golden trace (expected '" + std::string(kMagic) + "')");
            continue;
        }
        if (line.rfind("# ", 0) == 0 && g.events.empty()) {
            const auto sp = line.find(' ', 2);
            g.header.add(line.substr(2, sp == std::string::npos ? std::string::npos : sp - 2),
                         sp == std::string::npos ? "" : line.substr(sp + 1));
            continue;
        }
        if (line.empty() || !std::isdigit(static_cast<unsigned char>(line[0])))
            throw InputError(path + ":" + std::to_string(n) + ": not an event line (CYCLE KIND ...)");
        g.events.push_back(line);
    }
    if (n == 0) throw InputError(path + ": empty, not a golden trace");
    return g;
}

void write_golden(const std::string& path, const GoldenHeader& h, const std::vector<std::string>& events) {
    std::ofstream f(path, std::ios::trunc);
    if (!f) throw InputError(path + ": cannot write the golden trace");
    f << kMagic << "\n";
    for (const auto& kv : h.fields) f << "# " << kv.first << " " << kv.second << "\n";
    for (const auto& e : events) f << e << "\n";
    if (!f) throw InputError(path + ": cannot write the golden trace");
}

std::string describe(const GoldenMismatch& m, const std::string& file, uint32_t frequency_hz) {
    char head[200];
    std::snprintf(head, sizeof head, "first difference at event %zu, cycle %" PRIu64 " (%.6f s)\n", m.index + 1, m.cycle,
                  double(m.cycle) / frequency_hz);
    char pc[120];
    std::snprintf(pc, sizeof pc, "  the chip was at PC 0x%04x", m.pc);
    return file + ": " + head + "  expected: " + m.expected + "\n" + "  got:      " + m.got + "\n" + pc +
           (m.function.empty() ? std::string(" (no function symbol there)") : " in " + m.function) + "\n";
}

std::string path_relative_to(const std::string& path, const std::string& base, bool up) {
    namespace fs = std::filesystem;
    if (path.empty()) return "-";
    std::error_code ec;
    const fs::path p = fs::weakly_canonical(fs::absolute(path), ec);
    const fs::path b = fs::weakly_canonical(fs::absolute(base), ec);
    const fs::path rel = p.lexically_relative(b);
    if (!rel.empty() && (up || *rel.begin() != "..")) return rel.string();
    return p.string();
}

std::string path_from(const std::string& stored, const std::string& base) {
    if (stored.empty() || stored == "-") return "";
    if (stored[0] == '/') return stored;
    return (std::filesystem::path(base) / stored).string();
}

// One line being built: its first cycle and the PC there, so the lines come out in cycle order and a
// mismatch names where the chip was when the event began.
struct Line {
    uint64_t cycle = 0, seq = 0;
    uint32_t pc = 0;
    std::string text;  // without the cycle
};

struct GoldenRecorder::Impl {
    Board& board;
    std::vector<Symbol> symbols;
    std::vector<Line> done;  // complete, waiting for the open ones that started earlier
    std::vector<std::string> out;
    std::vector<std::string> expected;
    bool checking = false, finished = false;
    bool detached = false;  // the recorder is gone: the board's listeners (which keep this alive) do nothing
    std::optional<GoldenMismatch> first;
    uint64_t seq = 0;

    struct Uart {
        bool open = false;
        Line line;
        std::string bytes;
        uint64_t last = 0;
    } tx, rx;
    struct Ocr {
        bool open = false;
        Line line;
        uint16_t value = 0, raw = 0xFFFF;
        uint64_t last = 0;
        int emitted = -1;
    } ocr;
    struct Adc {
        bool open = false;
        Line line;
        uint8_t channel = 0;
        uint16_t code = 0;
        uint64_t last = 0, interval = 0, count = 0;
    } adc;
    struct Reset {
        bool open = false;
        Line line;
    } reset;
    size_t eeprom_seen = 0;
    // The last EECR access. Eeprom's own hook logs the write, and it may run after ours, so a write is
    // taken at the next event; a write logged at this cycle gets this access's PC (its instruction's).
    uint64_t eecr_cycle = UINT64_MAX;
    uint32_t eecr_pc = 0;

    explicit Impl(Board& b) : board(b) {}

    uint64_t now() const { return board.sim().cycles(); }
    Line start() {
        Line l;
        l.cycle = now();
        l.pc = board.sim().avr()->pc;
        l.seq = seq++;
        return l;
    }
    void complete(Line l) { done.push_back(std::move(l)); }

    // Closes what a pause has ended, takes new EEPROM writes, and hands out every complete line that no
    // open one precedes.
    void tick() {
        const uint64_t t = now();
        for (Uart* u : {&tx, &rx})
            if (u->open && t > u->last + kUartPause) close_uart(*u, u == &tx ? "tx" : "rx");
        if (ocr.open && t > ocr.last + kOcrMerge) close_ocr();
        drain_eeprom();
        release();
    }
    void drain_eeprom() {
        const auto& w = board.eeprom().writes();
        for (; eeprom_seen < w.size(); ++eeprom_seen) {
            Line l = start();
            l.cycle = w[eeprom_seen].cycle;
            if (l.cycle == eecr_cycle) l.pc = eecr_pc;
            char buf[32];
            std::snprintf(buf, sizeof buf, "ee 0x%03x=0x%02x", w[eeprom_seen].address, w[eeprom_seen].value);
            l.text = buf;
            complete(std::move(l));
        }
    }
    void release(bool all = false) {
        uint64_t limit = UINT64_MAX;
        if (!all) {
            if (tx.open) limit = std::min(limit, tx.line.cycle);
            if (rx.open) limit = std::min(limit, rx.line.cycle);
            if (ocr.open) limit = std::min(limit, ocr.line.cycle);
            if (adc.open) limit = std::min(limit, adc.line.cycle);
            if (reset.open) limit = std::min(limit, reset.line.cycle);
        }
        std::stable_sort(done.begin(), done.end(), [](const Line& a, const Line& b) {
            return a.cycle != b.cycle ? a.cycle < b.cycle : a.seq < b.seq;
        });
        size_t n = 0;
        while (n < done.size() && (all || done[n].cycle < limit)) emit(done[n++]);
        done.erase(done.begin(), done.begin() + long(n));
    }
    void emit(const Line& l) {
        const std::string s = std::to_string(l.cycle) + " " + l.text;
        const size_t i = out.size();
        out.push_back(s);
        if (checking && !first && (i >= expected.size() || expected[i] != s)) {
            GoldenMismatch m;
            m.index = i;
            m.expected = i < expected.size() ? expected[i] : "(end of trace)";
            m.got = s;
            m.cycle = i < expected.size() ? std::min(l.cycle, leading_cycle(expected[i])) : l.cycle;
            m.pc = l.pc;
            m.function = function_at(l.pc);
            first = m;
        }
    }
    std::string function_at(uint32_t pc) const {
        for (const auto& s : symbols)
            if (pc >= s.lo && pc < s.hi) return s.name;
        return "";
    }

    void close_uart(Uart& u, const char* kind) {
        u.line.text = std::string(kind) + " " + escape(u.bytes) + " +" + std::to_string(u.last - u.line.cycle);
        complete(std::move(u.line));
        u.open = false;
        u.bytes.clear();
    }
    void uart_byte(Uart& u, const char* kind, uint8_t b) {
        tick();
        if (!u.open) {
            u.line = start();
            u.open = true;
        }
        u.bytes += char(b);
        u.last = now();
        if (b == '\n' || u.bytes.size() >= kUartMaxBytes) close_uart(u, kind);
        release();
    }

    void close_ocr() {
        ocr.open = false;
        if (int(ocr.value) == ocr.emitted) return;  // written back to what it was
        ocr.emitted = ocr.value;
        ocr.line.text = "oc1a " + std::to_string(ocr.value);
        complete(std::move(ocr.line));
    }
    void ocr_touched() {
        const avr_t* avr = board.sim().avr();
        const uint16_t v = uint16_t(avr->data[kOcr1al] | (avr->data[kOcr1ah] << 8));
        if (v == ocr.raw) return;  // iomem IRQs fire on reads too
        ocr.raw = v;
        tick();
        if (!ocr.open) {
            ocr.line = start();
            ocr.open = true;
        }
        ocr.value = v;
        ocr.last = now();
        release();
    }

    void close_adc() {
        adc.open = false;
        std::string s = "adc" + std::to_string(adc.channel) + " " + std::to_string(adc.code);
        if (adc.count > 1) s += " x" + std::to_string(adc.count) + "/" + std::to_string(adc.interval);
        adc.line.text = s;
        complete(std::move(adc.line));
    }
    void adc_start(uint8_t ch, uint16_t code) {
        tick();
        const uint64_t t = now();
        // a run: the same channel and code at a constant interval
        if (adc.open && adc.channel == ch && adc.code == code && (adc.count == 1 || t - adc.last == adc.interval)) {
            adc.interval = t - adc.last;
            adc.last = t;
            ++adc.count;
            return;
        }
        if (adc.open) close_adc();
        adc.line = start();
        adc.open = true;
        adc.channel = ch;
        adc.code = code;
        adc.last = t;
        adc.count = 1;
        adc.interval = 0;
        release();
    }

    void reset_seen() {
        tick();
        if (reset.open) close_reset();
        // a reset clears OCR1A without a write: the next duty is a change from 0
        if (ocr.open) close_ocr();
        ocr.raw = 0;
        ocr.emitted = 0;
        reset.line = start();
        reset.open = true;
        // MCUSR is set after avr_reset (power_on, external_reset): read it one cycle later
        board.sim().at_cycle(now() + 1, [this] {
            if (detached || !reset.open) return;
            close_reset();
            release();
        });
    }
    void close_reset() {
        const DeviceFacts& d = board.sim().device();
        const uint8_t m = board.sim().avr()->data[d.mcusr];
        std::string s = "reset";
        if (m & d.porf) s += " PORF";
        if (m & d.extrf) s += " EXTRF";
        if (m & 0x08) s += " WDRF";  // MCUSR bit 3 on the ATmega88/168/328P
        if (m & 0x04) s += " BORF";
        char buf[16];
        std::snprintf(buf, sizeof buf, " mcusr=0x%02x", m);
        reset.line.text = s + buf;
        reset.open = false;
        complete(std::move(reset.line));
    }

    // The screen once it has settled (Lcd::on_change, 10 ms after the update's last byte): stamped with
    // the cycle it was reported at, so it sorts with the rest.
    void lcd_change(const std::string& l0, const std::string& l1) {
        tick();
        Line l = start();
        l.text = "lcd " + escape(l0) + " " + escape(l1);
        complete(std::move(l));
        release();
    }

    void finish() {
        board.lcd().flush();
        drain_eeprom();
        if (tx.open) close_uart(tx, "tx");
        if (rx.open) close_uart(rx, "rx");
        if (ocr.open) close_ocr();
        if (adc.open) close_adc();
        if (reset.open) close_reset();
        release(true);
        Simulator& sim = board.sim();
        const StackReport st = sim.stack_report();
        char buf[96];
        if (st.high_water > st.ramend)
            std::snprintf(buf, sizeof buf, "stack never written");
        else
            std::snprintf(buf, sizeof buf, "stack high_water=0x%03x free=%d", st.high_water, st.bss_end ? st.free_bytes() : -1);
        Line l = start();
        l.text = buf;
        emit(l);
        const DeviceFacts& d = sim.device();
        l.text = "sram fnv1a=" + hex64(fnv1a(sim.avr()->data + d.sram_start, size_t(d.ramend - d.sram_start + 1)));
        emit(l);
        const auto ee = board.eeprom().contents();
        l.text = "eeprom fnv1a=" + hex64(fnv1a(ee.data(), ee.size()));
        emit(l);
        if (checking && !first && out.size() < expected.size()) {
            GoldenMismatch m;
            m.index = out.size();
            m.expected = expected[out.size()];
            m.got = "(end of trace)";
            m.cycle = leading_cycle(m.expected);
            m.pc = sim.avr()->pc;
            m.function = function_at(m.pc);
            first = m;
        }
    }
};

namespace {
void on_rx(avr_irq_t*, uint32_t v, void* p) {
    auto* i = static_cast<GoldenRecorder::Impl*>(p);
    i->uart_byte(i->rx, "rx", uint8_t(v));
}
void on_ocr(avr_irq_t*, uint32_t, void* p) { static_cast<GoldenRecorder::Impl*>(p)->ocr_touched(); }
void on_eecr(avr_irq_t*, uint32_t, void* p) {
    auto* i = static_cast<GoldenRecorder::Impl*>(p);
    i->tick();
    i->eecr_cycle = i->now();
    i->eecr_pc = i->board.sim().avr()->pc;
}
}  // namespace

namespace {
avr_irq_t* rx_irq(avr_t* avr) { return avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_INPUT); }
avr_irq_t* ocr_irq(avr_t* avr) { return avr_iomem_getirq(avr, kOcr1al, nullptr, AVR_IOMEM_IRQ_ALL); }
avr_irq_t* eecr_irq(avr_t* avr) { return avr_iomem_getirq(avr, kEecr, nullptr, AVR_IOMEM_IRQ_ALL); }
}  // namespace

GoldenRecorder::GoldenRecorder(Board& board, const std::vector<std::string>& elf_images)
    : impl_(std::make_shared<Impl>(board)) {
    for (const auto& p : elf_images) read_functions(p, impl_->symbols);
    std::shared_ptr<Impl> i = impl_;
    avr_t* avr = board.sim().avr();
    board.uart().on_byte([i](uint64_t, uint8_t b) { if (!i->detached) i->uart_byte(i->tx, "tx", b); });
    avr_irq_register_notify(rx_irq(avr), on_rx, i.get());
    avr_irq_register_notify(ocr_irq(avr), on_ocr, i.get());
    avr_irq_register_notify(eecr_irq(avr), on_eecr, i.get());
    board.adc().on_sample([i](uint8_t ch, double, uint16_t code) { if (!i->detached) i->adc_start(ch, code); });
    board.sim().on_reset([i] { if (!i->detached) i->reset_seen(); });
    board.lcd().on_change([i](double, const std::string& l0, const std::string& l1) {
        if (!i->detached) i->lcd_change(l0, l1);
    });
}

GoldenRecorder::~GoldenRecorder() {
    avr_t* avr = impl_->board.sim().avr();
    avr_irq_unregister_notify(rx_irq(avr), on_rx, impl_.get());
    avr_irq_unregister_notify(ocr_irq(avr), on_ocr, impl_.get());
    avr_irq_unregister_notify(eecr_irq(avr), on_eecr, impl_.get());
    impl_->detached = true;
}

void GoldenRecorder::expect(std::vector<std::string> recorded) {
    impl_->expected = std::move(recorded);
    impl_->checking = true;
}

void GoldenRecorder::finish() {
    if (impl_->finished) return;
    impl_->finished = true;
    impl_->finish();
}

const std::vector<std::string>& GoldenRecorder::events() const { return impl_->out; }
std::optional<GoldenMismatch> GoldenRecorder::mismatch() const { return impl_->first; }

}  // namespace pssim
