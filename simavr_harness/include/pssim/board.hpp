// The simulated MiniMEXLE: the ATmega88 with the parts wired as on the board (avr/board/board_map.hpp):
// OC1A drives the plant (the RC by default), the plant's output feeds ADC5, ADC4 carries the optional
// setpoint potentiometer, UART0 at 38400 baud, the EEPROM backed by a file. A trace at a fixed step
// records what pssim writes to CSV/VCD.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "psdesign/plant.hpp"
#include "pssim/adc_feed.hpp"
#include "pssim/eeprom.hpp"
#include "pssim/pwm_output.hpp"
#include "pssim/simulator.hpp"
#include "pssim/uart.hpp"
#include "pssim/vcd.hpp"

namespace pssim {

struct BoardOptions {
    std::string application;  // ELF or HEX; empty = none (bootloader alone)
    std::string bootloader;   // ELF or HEX; empty = none
    std::string eeprom_file;  // loaded at start, saved at power cycles and at the end; empty = none
    bool strict = false;      // fail on Timer1 patterns simavr 1.6 emulates wrongly
};

struct TraceRow {
    double t_s, y_V, u_V;
    uint16_t adc;
    bool load;
    double w_V, m_V;  // as the firmware reports them in its data lines (NaN before the first)
};

class Board {
public:
    explicit Board(const BoardOptions& o);
    ~Board();

    Simulator& sim() { return sim_; }
    Uart& uart() { return *uart_; }
    AdcFeed& adc() { return *adc_; }
    PwmOutput& pwm() { return *pwm_; }
    Eeprom& eeprom() { return *eeprom_; }
    psdesign::Plant& plant() { return *plant_; }

    // Replaces the RC by another plant (before start()).
    void use_plant(std::unique_ptr<psdesign::Plant> p);
    void set_load(bool on, double ohms);
    bool load() const { return load_on_; }
    void set_setpoint_voltage(double volts);  // the potentiometer on ADC4

    void start();        // EEPROM file loaded, power-on reset
    void power_cycle();  // EEPROM saved to its file, power-on reset (EEPROM and flash kept)
    void save_eeprom() const;
    bool run_until(double t_s) { return sim_.run_until(t_s); }

    // Records a TraceRow every dt seconds (and VCD changes when vcd is given).
    void enable_trace(double dt_s, VcdWriter* vcd = nullptr);
    const std::vector<TraceRow>& trace() const { return trace_; }

    // The last w and m the firmware reported (V); NaN before the first data line.
    double reported_w() const { return w_V_; }
    double reported_m() const { return m_V_; }

private:
    void parse_data_line(const std::string& line);

    BoardOptions opt_;
    Simulator sim_;
    std::unique_ptr<PwmOutput> pwm_;
    std::unique_ptr<AdcFeed> adc_;
    std::unique_ptr<Uart> uart_;
    std::unique_ptr<Eeprom> eeprom_;
    std::unique_ptr<psdesign::Plant> plant_;
    bool load_on_ = false;
    double w_V_, m_V_;
    std::vector<TraceRow> trace_;
    VcdWriter* vcd_ = nullptr;
    int vcd_pwm_ = -1, vcd_y_ = -1, vcd_adc_ = -1, vcd_tx_ = -1, vcd_load_ = -1;
};

}  // namespace pssim
