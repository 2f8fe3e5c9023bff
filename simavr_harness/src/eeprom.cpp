#include "pssim/eeprom.hpp"

#include <simavr/avr_eeprom.h>
#include <simavr/sim_avr.h>
#include <simavr/sim_io.h>

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>

namespace pssim {

namespace {
constexpr uint16_t kEecr = 0x3F, kEearl = 0x41, kEearh = 0x42;
constexpr uint8_t kEepe = 0x02, kEempe = 0x04;
}  // namespace

Eeprom::Eeprom(Simulator& sim) : sim_(sim), write_cycles_(sim.seconds_to_cycles(kWriteTime)) {
    avr_eeprom_desc_t d;
    std::memset(&d, 0, sizeof d);
    d.ee = nullptr;  // GET with ee = NULL returns simavr's live array (the ioctl returns -1 anyway)
    d.size = kSize;
    avr_ioctl(sim.avr(), AVR_IOCTL_EEPROM_GET, &d);
    mem_ = d.ee;
    if (!mem_) throw std::runtime_error("libsimavr: no EEPROM on this core");
    std::memcpy(shadow_, mem_, kSize);
    avr_irq_register_notify(avr_iomem_getirq(sim.avr(), kEecr, nullptr, AVR_IOMEM_IRQ_ALL), on_eecr, this);
}

std::vector<uint8_t> Eeprom::contents() const { return std::vector<uint8_t>(mem_, mem_ + kSize); }

void Eeprom::set_contents(const std::vector<uint8_t>& bytes) {
    std::memset(mem_, 0xFF, kSize);
    std::memcpy(mem_, bytes.data(), bytes.size() < kSize ? bytes.size() : kSize);
    std::memcpy(shadow_, mem_, kSize);
}

void Eeprom::load_file(const std::string& path) {
    // The file is the user's: one of the wrong size (another device's dump, a HEX file, anything) is
    // refused untouched rather than truncated or padded by the save at the end of the run.
    std::vector<uint8_t> bytes(kSize, 0xFF);
    struct stat st;
    if (::stat(path.c_str(), &st) != 0) {
        if (errno != ENOENT) throw InputError(path + ": " + std::strerror(errno));
        // missing: an erased EEPROM, and the file is created at the first save; its directory must
        // exist and be writable, or the run would fail only at its end
        const auto slash = path.find_last_of('/');
        const std::string dir = slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
        if (::access(dir.c_str(), W_OK) != 0)
            throw InputError(path + ": cannot create the EEPROM file (" + dir + ": " + std::strerror(errno) + ")");
    } else {
        if (!S_ISREG(st.st_mode)) throw InputError(path + ": not a regular file (an EEPROM file holds 512 bytes)");
        if (st.st_size != kSize)
            throw InputError(path + ": " + std::to_string(st.st_size) + " bytes, but an EEPROM file holds exactly " +
                             std::to_string(kSize) + " (the file is left as it is)");
        if (::access(path.c_str(), R_OK | W_OK) != 0)
            throw InputError(path + ": the EEPROM file must be readable and writable (" + std::strerror(errno) + ")");
        std::ifstream f(path, std::ios::binary);
        f.read(reinterpret_cast<char*>(bytes.data()), kSize);
        if (!f || f.gcount() != kSize) throw InputError(path + ": cannot read the EEPROM file");
    }
    set_contents(bytes);
}

void Eeprom::save_file(const std::string& path) const {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    if (!f) throw InputError(path + ": cannot write the EEPROM file");
    f.write(reinterpret_cast<const char*>(mem_), kSize);
}

// EECR is touched (read or written). simavr performs the write inside its own EECR handler, so a
// changed byte shows that a write happened in this instruction.
void Eeprom::on_eecr(avr_irq_t*, uint32_t, void* param) {
    auto* self = static_cast<Eeprom*>(param);
    avr_t* avr = self->sim_.avr();
    const uint64_t now = self->sim_.cycles();
    const uint16_t addr = uint16_t((avr->data[kEearl] | (avr->data[kEearh] << 8)) % kSize);
    // (rewriting a byte with its own value is not seen: it changes nothing the tests could observe)
    if (self->mem_[addr] != self->shadow_[addr]) {
        self->writes_.push_back({now, addr, self->shadow_[addr], self->mem_[addr]});
        self->shadow_[addr] = self->mem_[addr];
        self->busy_until_ = now + self->write_cycles_;
        self->sim_.at_cycle(now + 1, [self] {
            // hold EEPE for the write time; simavr cleared it at once
            self->sim_.avr()->data[kEecr] |= kEepe;
        });
        self->sim_.at_cycle(self->busy_until_, [self] {
            if (self->sim_.cycles() >= self->busy_until_) self->sim_.avr()->data[kEecr] &= uint8_t(~(kEepe | kEempe));
        });
    }
    // keep EEPE visible while a write is in progress, whatever simavr did
    if (now < self->busy_until_) avr->data[kEecr] |= kEepe;
}

void Eeprom::cut_power_at(uint64_t cycle, uint32_t seed) {
    rng_.seed(seed);
    sim_.at_cycle(cycle, [this] { cut_now(); });
}

void Eeprom::cut_now() {
    cut_ = true;
    const uint64_t now = sim_.cycles();
    torn_ = -1;
    if (!writes_.empty() && now < writes_.back().cycle + write_cycles_) {
        const EepromWrite& w = writes_.back();
        // mid-write: neither old nor new is guaranteed; pick a value that is neither when possible
        uint8_t v = uint8_t(rng_());
        if (v == w.value || v == w.old_value) v = uint8_t(w.value ^ 0x5A ^ (w.old_value == (w.value ^ 0x5A) ? 0x0F : 0));
        mem_[w.address] = v;
        shadow_[w.address] = v;
        torn_ = w.address;
    }
    sim_.request_stop();
}

}  // namespace pssim
