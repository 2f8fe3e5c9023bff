#include "pssim/board.hpp"

#include <cmath>
#include <cstdlib>
#include <limits>

#include "../../avr/board/board_map.hpp"
#include "psdesign/rc_plant.hpp"

namespace pssim {

namespace {
constexpr double kHigh = board::kAdcRefMillivolts / 1000.0;  // the pin drives 0 / 5 V
}

Board::Board(const BoardOptions& o)
    : opt_(o), sim_(board::kCpuHz), w_V_(std::numeric_limits<double>::quiet_NaN()), m_V_(w_V_) {
    if (!o.application.empty()) sim_.load_application(o.application);
    if (!o.bootloader.empty()) sim_.load_bootloader(o.bootloader);
    if (o.application.empty() && o.bootloader.empty()) throw InputError("no image to run (no firmware, no bootloader)");
    pwm_ = std::make_unique<PwmOutput>(sim_, o.strict);
    adc_ = std::make_unique<AdcFeed>(sim_);
    uart_ = std::make_unique<Uart>(sim_, board::kUartBaud);
    eeprom_ = std::make_unique<Eeprom>(sim_);
    plant_ = std::make_unique<psdesign::RcPlant>(board::kPlantR, board::kPlantC);
    pwm_->on_edge([this](uint64_t cycle, bool level) {
        plant_->set_input(sim_.cycles_to_seconds(cycle), level ? kHigh : 0.0);
        if (vcd_) vcd_->change(vcd_pwm_, sim_.cycles_to_seconds(cycle), level);
    });
    adc_->set_source(board::kPlantAdcChannel, [this](double t) { return plant_->predict(t); });
    uart_->on_line([this](double, const std::string& line) { parse_data_line(line); });
}

Board::~Board() = default;

void Board::use_plant(std::unique_ptr<psdesign::Plant> p) { plant_ = std::move(p); }

void Board::set_load(bool on, double ohms) {
    plant_->set_load(sim_.time(), on, ohms);
    load_on_ = on;
    if (vcd_) vcd_->change(vcd_load_, sim_.time(), on);
}

void Board::set_setpoint_voltage(double volts) { adc_->set_constant(board::kSetpointAdcChannel, volts); }

void Board::start() {
    if (!opt_.eeprom_file.empty()) eeprom_->load_file(opt_.eeprom_file);
    sim_.power_on();
}

void Board::save_eeprom() const {
    if (!opt_.eeprom_file.empty()) eeprom_->save_file(opt_.eeprom_file);
}

void Board::power_cycle() {
    save_eeprom();
    sim_.power_on();
}

// Data lines are label:value pairs (Arduino Serial Plotter style); w and m are in mV.
void Board::parse_data_line(const std::string& line) {
    auto field = [&line](const char* label, double& out) {
        const std::string key = std::string(label) + ":";
        for (size_t pos = line.find(key); pos != std::string::npos; pos = line.find(key, pos + 1)) {
            if (pos != 0 && line[pos - 1] != ',' && line[pos - 1] != ' ' && line[pos - 1] != '\t') continue;
            char* end = nullptr;
            const double v = std::strtod(line.c_str() + pos + key.size(), &end);
            if (end != line.c_str() + pos + key.size()) out = v / 1000.0;
            return;
        }
    };
    field("w", w_V_);
    field("m", m_V_);
}

void Board::enable_trace(double dt_s, VcdWriter* vcd) {
    vcd_ = vcd;
    if (vcd_) {
        vcd_pwm_ = vcd_->add_wire("oc1a_pb1", 1);
        vcd_y_ = vcd_->add_real("y_V");
        vcd_adc_ = vcd_->add_wire("adc5_code", 10);
        vcd_tx_ = vcd_->add_wire("uart_tx_byte", 8);
        vcd_load_ = vcd_->add_wire("load", 1);
        uart_->on_byte([this](uint64_t cycle, uint8_t b) { vcd_->change(vcd_tx_, sim_.cycles_to_seconds(cycle), b); });
    }
    const uint64_t step = sim_.seconds_to_cycles(dt_s);
    sim_.every(step, [this](uint64_t cycle) {
        const double t = sim_.cycles_to_seconds(cycle);
        const double y = plant_->output(t);
        const uint16_t code = adc_->last_code(board::kPlantAdcChannel);
        trace_.push_back({t, y, pwm_->mean_voltage(cycle), code, load_on_, w_V_, m_V_});
        if (vcd_) {
            vcd_->change_real(vcd_y_, t, y);
            vcd_->change(vcd_adc_, t, code);
        }
        return true;
    });
}

}  // namespace pssim
