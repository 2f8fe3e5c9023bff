// A small VCD writer (for GTKWave): digital and vector signals plus real-valued analog signals
// (voltages), time in nanoseconds of simulated time.
#pragma once
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

namespace pssim {

class VcdWriter {
public:
    explicit VcdWriter(const std::string& path);
    // Declare all signals before the first change.
    int add_wire(const std::string& name, int bits);
    int add_real(const std::string& name);
    void change(int signal, double t_s, uint64_t value);
    void change_real(int signal, double t_s, double value);

private:
    struct Signal {
        std::string id, name;
        int bits;  // 0 = real
        bool has_value = false;
        uint64_t last = 0;
        double last_real = 0;
    };
    void header();
    void stamp(double t_s);
    std::ofstream out_;
    std::vector<Signal> signals_;
    bool started_ = false;
    uint64_t last_ns_ = ~0ull;
};

}  // namespace pssim
