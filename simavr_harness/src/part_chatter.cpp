#include "part_chatter.hpp"

#include <cstdio>
#include <cstring>
#include <mutex>
#include <string>

namespace pssim {

namespace {

// The beginnings of the part's lines; a line is held only while it may still become one of them.
const char* const kChatter[] = {"hd44780_", "LCD: "};

struct Filter {
    std::FILE* out;
    std::string held;   // the start of a line that may still be chatter
    int state = 0;      // this line: 0 undecided, 1 passed on, -1 dropped

    void decide() {
        for (const char* c : kChatter) {
            const size_t n = std::min(held.size(), std::strlen(c));
            if (held.compare(0, n, c, n) != 0) continue;
            if (n == std::strlen(c)) state = -1;  // chatter: drop to the end of the line
            return;                               // still a prefix of it: keep holding
        }
        state = 1;
        std::fwrite(held.data(), 1, held.size(), out);
    }
    void put(char ch) {
        if (state == 1) std::fputc(ch, out);
        else if (state == 0) {
            held += ch;
            decide();
        }
        if (ch == '\n') {
            held.clear();
            state = 0;
        }
    }
};

ssize_t filter_write(void* cookie, const char* buf, size_t n) {
    auto* f = static_cast<Filter*>(cookie);
    for (size_t i = 0; i < n; ++i) f->put(buf[i]);
    std::fflush(f->out);  // fflush(stdout) must still reach the terminal or file (pssim --pty's banner)
    return ssize_t(n);
}

}  // namespace

void silence_part_chatter() {
    static std::once_flag once;
    std::call_once(once, [] {
        std::fflush(stdout);
        static Filter filter{stdout, {}, 0};  // lives as long as the process
        cookie_io_functions_t io{};
        io.write = filter_write;
        if (std::FILE* f = fopencookie(&filter, "w", io)) {
            std::setvbuf(f, nullptr, _IONBF, 0);  // no second buffer: output order as written
            stdout = f;
        }
    });
}

}  // namespace pssim
