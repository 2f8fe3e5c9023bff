#include "pssim/uart.hpp"

#include <simavr/avr_uart.h>
extern "C" {  // libsimavrparts' header has no extern "C" of its own
#include <simavr/parts/uart_pty.h>
}
#include <simavr/sim_avr.h>
#include <simavr/sim_io.h>
#include <unistd.h>

#include <cstdio>
#include <algorithm>
#include <cstring>

namespace pssim {

struct Uart::Pty {
    uart_pty_t p;
    bool running = false;
};

Uart::Uart(Simulator& sim, uint32_t baud) : sim_(sim) {
    frame_cycles_ = (uint64_t(sim.frequency()) * 10 + baud - 1) / baud;  // start + 8 data + stop
    avr_t* avr = sim.avr();
    avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUTPUT), on_output, this);
    avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUT_XON), on_xon, this);
    avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUT_XOFF), on_xoff, this);
}

Uart::~Uart() {
    if (pty_ && pty_->running) {
        // uart_pty_stop() hangs when SIGINT is ignored (background jobs): cancel the thread instead.
        pthread_cancel(pty_->p.thread);
        pthread_join(pty_->p.thread, nullptr);
    }
    if (!link_.empty()) ::unlink(link_.c_str());
}

void Uart::on_output(avr_irq_t*, uint32_t v, void* param) {
    auto* self = static_cast<Uart*>(param);
    const uint8_t b = uint8_t(v);
    self->tx_.push_back({self->sim_.cycles(), b});
    for (auto& fn : self->byte_listeners_) fn(self->sim_.cycles(), b);
    if (b == '\n') {
        std::string line = self->line_;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        self->line_.clear();
        for (auto& fn : self->line_listeners_) fn(self->sim_.time(), line);
    } else if (self->line_.size() < 4096) {
        self->line_ += char(b);
    }
}

void Uart::on_xon(avr_irq_t*, uint32_t, void* param) { static_cast<Uart*>(param)->xoff_ = false; }
void Uart::on_xoff(avr_irq_t*, uint32_t, void* param) { static_cast<Uart*>(param)->xoff_ = true; }

void Uart::send(const std::string& bytes, double t_s) {
    const uint64_t at = sim_.seconds_to_cycles(t_s);
    const bool idle = queue_.empty();
    for (unsigned char c : bytes) queue_.push_back({at, c});
    // The pump runs only while bytes wait (a timer per frame would cost more than a sleeping AVR).
    if (idle && !queue_.empty()) {
        const uint64_t now = sim_.cycles();
        const uint64_t first = std::max({at, next_free_, now + 1});
        sim_.at_cycle(first, [this] { pump_and_rearm(); });
    }
}

void Uart::pump_and_rearm() {
    pump(sim_.cycles());
    if (!queue_.empty()) {
        const uint64_t now = sim_.cycles();
        const uint64_t next = std::max({queue_.front().earliest, next_free_, now + 1});
        sim_.at_cycle(next, [this] { pump_and_rearm(); });
    }
}

// One 10-bit frame at the rate the firmware configured (UBRR0, U2X0), or the nominal rate before it has.
uint64_t Uart::frame_cycles() const {
    const uint8_t* d = sim_.avr()->data;
    const uint32_t ubrr = uint32_t(d[0xC4] | ((d[0xC5] & 0x0F) << 8));
    if (!(d[0xC1] & 0x10)) return frame_cycles_;  // RXEN off: not configured yet
    const uint32_t per_bit = ((d[0xC0] & 0x02) ? 8u : 16u) * (ubrr + 1);
    return uint64_t(per_bit) * 10;
}

bool Uart::pump(uint64_t cycle) {
    if (queue_.empty() || cycle < queue_.front().earliest || cycle < next_free_) return true;
    if (xoff_) {
        next_free_ = cycle + frame_cycles();  // try again one frame later
        return true;
    }
    const uint8_t b = queue_.front().value;
    queue_.pop_front();
    next_free_ = cycle + frame_cycles();
    avr_raise_irq(avr_io_getirq(sim_.avr(), AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_INPUT), b);
    return true;
}

std::string Uart::open_pty(const std::string& link_path) {
    pty_ = std::make_unique<Pty>();
    std::memset(&pty_->p, 0, sizeof pty_->p);
    uart_pty_init(sim_.avr(), &pty_->p);
    uart_pty_connect(&pty_->p, '0');
    pty_->running = true;
    uint32_t flags = 0;  // uart_pty_connect only clears STDIO; keep POLL_SLEEP off as well
    avr_ioctl(sim_.avr(), AVR_IOCTL_UART_SET_FLAGS('0'), &flags);
    const std::string name = pty_->p.port[0].slavename;
    if (!link_path.empty()) {
        ::unlink(link_path.c_str());
        if (::symlink(name.c_str(), link_path.c_str()) != 0)
            throw InputError("--pty " + link_path + ": cannot create the link: " + std::strerror(errno));
        link_ = link_path;
    }
    return name;
}

}  // namespace pssim
