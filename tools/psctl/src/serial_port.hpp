// A serial line at 38400 8N1, raw (a USB-serial adapter, or pssim's pseudo-terminal): POSIX termios.
#pragma once
#include <chrono>
#include <optional>
#include <stdexcept>
#include <string>

namespace psctl {

// The port cannot be used, or the device did not answer as a pscontrol board: exit status 3.
class LinkError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

class SerialPort {
public:
    using Clock = std::chrono::steady_clock;
    // Opens the port for this process alone (flock: a second psctl gets "port busy"); throws LinkError
    // naming the path and the reason.
    explicit SerialPort(const std::string& path);
    ~SerialPort();
    SerialPort(const SerialPort&) = delete;
    SerialPort& operator=(const SerialPort&) = delete;

    // All of bytes, or LinkError when the port takes none for timeout_s (a stalled line).
    void write(const std::string& bytes, double timeout_s);
    // The next line without its CR/LF, or nothing by the deadline, however many bytes arrive before it.
    // Bytes that never formed a line are kept in stray() for error messages. Throws Interrupted once
    // g_interrupted is set, unless interruptible(false).
    std::optional<std::string> read_line(Clock::time_point deadline);
    std::optional<std::string> read_line(double timeout_s);
    // false while the board is being restored after Ctrl-C: those waits run to their deadline.
    void interruptible(bool on) { interruptible_ = on; }
    const std::string& path() const { return path_; }
    const std::string& stray() const { return partial_; }

private:
    void check_interrupt() const;
    std::string path_;
    int fd_ = -1;
    std::string partial_;
    bool interruptible_ = true;
};

// The deadline timeout_s from now.
SerialPort::Clock::time_point deadline_in(double timeout_s);

}  // namespace psctl
