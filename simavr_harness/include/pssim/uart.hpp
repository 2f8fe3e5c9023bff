// UART0 of the simulated board: every byte the firmware sends with its cycle, complete lines for
// listeners, and bytes injected at scheduled times paced at the line rate the firmware configured
// (UBRR0, U2X0: one 10-bit frame per byte, never faster than a real line, never while simavr signals
// XOFF). A pseudo-terminal mode exposes
// the UART to real clients (picocom, avrdude, psctl, socat) through libsimavrparts' uart_pty.
#pragma once
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "pssim/simulator.hpp"

struct avr_irq_t;

namespace pssim {

struct UartByte {
    uint64_t cycle;
    uint8_t value;
};

class Uart {
public:
    using LineFn = std::function<void(double t_s, const std::string& line)>;

    Uart(Simulator& sim, uint32_t baud);
    ~Uart();

    // Queues bytes to arrive no earlier than t_s (s, simulated); they then follow at the line rate.
    void send(const std::string& bytes, double t_s);
    void send_line(const std::string& line, double t_s) { send(line + "\n", t_s); }
    size_t pending() const { return queue_.size(); }

    void on_line(LineFn fn) { line_listeners_.push_back(std::move(fn)); }
    void on_byte(std::function<void(uint64_t cycle, uint8_t b)> fn) { byte_listeners_.push_back(std::move(fn)); }
    const std::vector<UartByte>& transmitted() const { return tx_; }

    // Real clients: a pty whose name is returned and linked from `link_path` (if not empty).
    std::string open_pty(const std::string& link_path);

private:
    struct Pty;
    static void on_output(::avr_irq_t*, uint32_t v, void* param);
    static void on_xon(::avr_irq_t*, uint32_t v, void* param);
    static void on_xoff(::avr_irq_t*, uint32_t v, void* param);
    bool pump(uint64_t cycle);
    uint64_t frame_cycles() const;
    void pump_and_rearm();

    Simulator& sim_;
    uint64_t frame_cycles_;
    struct Pending {
        uint64_t earliest;
        uint8_t value;
    };
    std::deque<Pending> queue_;
    uint64_t next_free_ = 0;
    bool xoff_ = false;
    std::vector<UartByte> tx_;
    std::string line_;
    std::vector<LineFn> line_listeners_;
    std::vector<std::function<void(uint64_t, uint8_t)>> byte_listeners_;
    std::unique_ptr<Pty> pty_;
    std::string link_;
};

}  // namespace pssim
