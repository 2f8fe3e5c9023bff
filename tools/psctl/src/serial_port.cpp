#include "serial_port.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/file.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "interrupt.hpp"

namespace psctl {

namespace {
// A wait on the port lasts at most this long before the interrupt flag is looked at again: a signal
// that lands between the check and poll() would otherwise go unnoticed until the deadline.
constexpr int kSliceMs = 100;

int ms_until(SerialPort::Clock::time_point deadline) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - SerialPort::Clock::now()).count();
    return int(std::clamp<long long>(left, 0, kSliceMs));
}
}  // namespace

SerialPort::Clock::time_point deadline_in(double timeout_s) {
    return SerialPort::Clock::now() +
           std::chrono::duration_cast<SerialPort::Clock::duration>(std::chrono::duration<double>(timeout_s));
}

SerialPort::SerialPort(const std::string& path) : path_(path) {
    fd_ = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
    if (fd_ < 0) throw LinkError(path + ": cannot open the port: " + std::strerror(errno));
    auto fail = [&](const std::string& what) {
        const std::string why = std::strerror(errno);
        ::close(fd_);
        fd_ = -1;
        throw LinkError(path + ": " + what + why);
    };
    // One client at a time: two would each read some of the other's replies and data lines. flock, not
    // TIOCEXCL: root ignores TIOCEXCL, and on a pty that the simulator keeps open it would outlive a
    // killed psctl; flock ends with the process.
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
        if (errno == EWOULDBLOCK) {
            errno = 0;
            ::close(fd_);
            fd_ = -1;
            throw LinkError(path + ": port busy: another program (psctl?) has it open");
        }
        fail("cannot lock the port: ");
    }
    termios tio{};
    if (tcgetattr(fd_, &tio) != 0) fail("not a serial port: ");
    cfmakeraw(&tio);
    cfsetispeed(&tio, B38400);
    cfsetospeed(&tio, B38400);
    tio.c_cflag |= CLOCAL | CREAD;
    tio.c_cflag &= ~(CSTOPB | PARENB | CRTSCTS);
    tio.c_cc[VMIN] = 0;
    tio.c_cc[VTIME] = 0;
    // TCSANOW, not TCSAFLUSH: a pty drops what is queued otherwise (docs/simulation.md)
    if (tcsetattr(fd_, TCSANOW, &tio) != 0) fail("cannot set 38400 8N1: ");
}

SerialPort::~SerialPort() {
    if (fd_ >= 0) ::close(fd_);
}

void SerialPort::check_interrupt() const {
    if (interruptible_ && g_interrupted) throw Interrupted();
}

void SerialPort::write(const std::string& bytes, double timeout_s) {
    const auto deadline = deadline_in(timeout_s);
    size_t done = 0;
    while (done < bytes.size()) {
        const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
        if (n > 0) {
            done += size_t(n);
            continue;
        }
        if (n < 0 && errno != EAGAIN && errno != EINTR)
            throw LinkError(path_ + ": write failed: " + std::strerror(errno));
        check_interrupt();
        if (Clock::now() >= deadline)
            throw LinkError(path_ + ": the port takes no data (a stalled line, or flow control)");
        pollfd p{fd_, POLLOUT, 0};
        ::poll(&p, 1, ms_until(deadline));
    }
}

std::optional<std::string> SerialPort::read_line(double timeout_s) { return read_line(deadline_in(timeout_s)); }

std::optional<std::string> SerialPort::read_line(Clock::time_point deadline) {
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
        check_interrupt();
        if (Clock::now() >= deadline) return std::nullopt;
        pollfd p{fd_, POLLIN, 0};
        const int r = ::poll(&p, 1, ms_until(deadline));
        if (r <= 0) continue;  // a slice over, or EINTR: the flag and the deadline are looked at above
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
