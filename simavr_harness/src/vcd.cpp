#include "pssim/vcd.hpp"

#include "pssim/simulator.hpp"

namespace pssim {

VcdWriter::VcdWriter(const std::string& path) : out_(path) {
    if (!out_) throw InputError(path + ": cannot write the VCD file");
}

int VcdWriter::add_wire(const std::string& name, int bits) {
    signals_.push_back({std::string(1, char('!' + signals_.size())), name, bits});
    return int(signals_.size() - 1);
}

int VcdWriter::add_real(const std::string& name) { return add_wire(name, 0); }

void VcdWriter::header() {
    out_ << "$timescale 1ns $end\n$scope module pscontrol $end\n";
    for (const auto& s : signals_)
        out_ << "$var " << (s.bits ? "wire " : "real ") << (s.bits ? s.bits : 64) << ' ' << s.id << ' ' << s.name
             << " $end\n";
    out_ << "$upscope $end\n$enddefinitions $end\n";
    started_ = true;
}

void VcdWriter::stamp(double t_s) {
    if (!started_) header();
    const uint64_t ns = uint64_t(t_s * 1e9 + 0.5);
    if (ns != last_ns_) {
        out_ << '#' << ns << '\n';
        last_ns_ = ns;
    }
}

void VcdWriter::change(int signal, double t_s, uint64_t value) {
    Signal& s = signals_.at(size_t(signal));
    if (s.has_value && s.last == value) return;
    stamp(t_s);
    s.has_value = true;
    s.last = value;
    if (s.bits == 1) {
        out_ << (value & 1) << s.id << '\n';
        return;
    }
    out_ << 'b';
    for (int i = s.bits - 1; i >= 0; --i) out_ << ((value >> i) & 1);
    out_ << ' ' << s.id << '\n';
}

void VcdWriter::change_real(int signal, double t_s, double value) {
    Signal& s = signals_.at(size_t(signal));
    if (s.has_value && s.last_real == value) return;
    stamp(t_s);
    s.has_value = true;
    s.last_real = value;
    out_ << 'r' << value << ' ' << s.id << '\n';
}

}  // namespace pssim
