// A serial line at 38400 8N1, raw (a USB-serial adapter, or pssim's pseudo-terminal): POSIX termios.
#pragma once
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
    explicit SerialPort(const std::string& path);  // throws LinkError naming the path and the reason
    ~SerialPort();
    SerialPort(const SerialPort&) = delete;
    SerialPort& operator=(const SerialPort&) = delete;

    void write(const std::string& bytes);
    // The next line without its CR/LF, or nothing within timeout_s. Bytes that never formed a line
    // are kept in stray() for error messages.
    std::optional<std::string> read_line(double timeout_s);
    const std::string& path() const { return path_; }
    const std::string& stray() const { return partial_; }

private:
    std::string path_;
    int fd_ = -1;
    std::string partial_;
};

}  // namespace psctl
