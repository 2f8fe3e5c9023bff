// What every fuzz target uses: a check that stops the run with a message (libFuzzer then saves the input
// as crash-<sha1> and prints how to run it again), and the input as text.
#pragma once
#include <cstdio>
#include <cstdlib>
#include <string>

#define FUZZ_CHECK(cond, ...)                                                                 \
    do {                                                                                      \
        if (!(cond)) {                                                                        \
            std::fprintf(stderr, "%s:%d: check failed: %s\n  ", __FILE__, __LINE__, #cond); \
            std::fprintf(stderr, __VA_ARGS__);                                                \
            std::fputc('\n', stderr);                                                         \
            std::abort();                                                                     \
        }                                                                                     \
    } while (0)

inline std::string fuzz_text(const unsigned char* data, size_t size) {
    return std::string(reinterpret_cast<const char*>(data), size);
}
