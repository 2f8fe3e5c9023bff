#include "serial_port.hpp"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>

namespace psctl {

SerialPort::SerialPort(const std::string& path) : path_(path) {
    fd_ = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
    if (fd_ < 0) throw LinkError(path + ": cannot open the port: " + std::strerror(errno));
    termios tio{};
    if (tcgetattr(fd_, &tio) != 0) {
        const std::string why = std::strerror(errno);
        ::close(fd_);
        throw LinkError(path + ": not a serial port: " + why);
    }
    cfmakeraw(&tio);
    cfsetispeed(&tio, B38400);
    cfsetospeed(&tio, B38400);
    tio.c_cflag |= CLOCAL | CREAD;
    tio.c_cflag &= ~(CSTOPB | PARENB | CRTSCTS);
    tio.c_cc[VMIN] = 0;
    tio.c_cc[VTIME] = 0;
    // TCSANOW, not TCSAFLUSH: a pty drops what is queued otherwise (docs/simulation.md)
    if (tcsetattr(fd_, TCSANOW, &tio) != 0) {
        const std::string why = std::strerror(errno);
        ::close(fd_);
        throw LinkError(path + ": cannot set 38400 8N1: " + why);
    }
}

SerialPort::~SerialPort() {
    if (fd_ >= 0) ::close(fd_);
}

void SerialPort::write(const std::string& bytes) {
    size_t done = 0;
    while (done < bytes.size()) {
        const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
        if (n > 0) {
            done += size_t(n);
        } else if (n < 0 && errno != EAGAIN && errno != EINTR) {
            throw LinkError(path_ + ": write failed: " + std::strerror(errno));
        } else {
            pollfd p{fd_, POLLOUT, 0};
            ::poll(&p, 1, 100);
        }
    }
}

std::optional<std::string> SerialPort::read_line(double timeout_s) {
    using clock = std::chrono::steady_clock;
    const auto deadline = clock::now() + std::chrono::duration<double>(timeout_s);
    for (;;) {
        const auto nl = partial_.find_first_of("\r\n");
        if (nl != std::string::npos) {
            std::string line = partial_.substr(0, nl);
            size_t skip = nl + 1;
            if (partial_[nl] == '\r' && skip < partial_.size() && partial_[skip] == '\n') ++skip;
            partial_.erase(0, skip);
            if (line.empty()) continue;  // the LF of a CR LF split across reads, or an empty line
            return line;
        }
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - clock::now()).count();
        if (left <= 0) return std::nullopt;
        pollfd p{fd_, POLLIN, 0};
        const int r = ::poll(&p, 1, int(left));
        if (r < 0 && errno == EINTR) return std::nullopt;  // Ctrl-C: the caller looks at its flag
        if (r <= 0) continue;
        if (p.revents & (POLLERR | POLLHUP | POLLNVAL))
            throw LinkError(path_ + ": the port went away (unplugged, or the simulator stopped)");
        char buf[256];
        const ssize_t n = ::read(fd_, buf, sizeof buf);
        if (n > 0) partial_.append(buf, size_t(n));
        else if (n < 0 && errno != EAGAIN && errno != EINTR)
            throw LinkError(path_ + ": read failed: " + std::strerror(errno));
        if (partial_.size() > 4096) partial_.erase(0, partial_.size() - 4096);  // garbage without newlines
    }
}

}  // namespace psctl
