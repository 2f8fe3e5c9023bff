// The simulated MiniMEXLE: the ATmega88 with the parts wired as on the board (avr/board/board_map.hpp):
// OC1A drives the plant (the RC by default), the plant's output feeds ADC5, ADC4 carries the optional
// setpoint potentiometer, UART0 at 38400 baud, the EEPROM backed by a file, the 2 x 16 LCD and the
// buttons S1..S4 on the LCD's data lines (lcd.hpp, buttons.hpp).
//
// The run is recorded as events (every PWM edge, ADC sample, load change, perturbation and firmware data
// line); the
// trace at a fixed step and the VCD are produced afterwards by replaying the plant from its initial
// state. So sampling a trace costs nothing while the AVR runs (a 1 kHz timer would cost more than a
// sleeping AVR) and the trace is exact at every step.
#pragma once
#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "psdesign/plant.hpp"
#include "pssim/adc_feed.hpp"
#include "pssim/buttons.hpp"
#include "pssim/eeprom.hpp"
#include "pssim/lcd.hpp"
#include "pssim/pwm_output.hpp"
#include "pssim/simulator.hpp"
#include "pssim/uart.hpp"

namespace pssim {

struct BoardOptions {
    std::string application;  // ELF or HEX; empty = none (bootloader alone)
    std::string bootloader;   // ELF or HEX; empty = none
    std::string eeprom_file;  // loaded at start, saved at power cycles and at the end; empty = none
    bool strict = false;      // fail on Timer1 patterns simavr 1.6 emulates wrongly
    std::string mcu = "";     // empty: the image says (resolve_mcu)
    std::optional<Fuses> fuses = std::nullopt;  // what software reads as fuses; empty: documented_fuses(mcu)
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
    Lcd& lcd() { return *lcd_; }
    // S1..S4 (n 0..3, board_map's kButtonPortCBit): pressed pulls the line low (buttons.hpp).
    void set_button(int n, bool pressed) { buttons_->set(n, pressed); }
    bool button(int n) const { return buttons_->pressed(n); }
    psdesign::Plant& plant() { return *plant_; }

    // Replaces the RC by another plant (before start()).
    void use_plant(std::unique_ptr<psdesign::Plant> p);
    void set_load(bool on, double ohms);
    bool load() const { return load_on_; }
    // A sudden step of the plant's output state by delta_V now (psdesign::Plant::perturb), recorded so the
    // trace replays it. Throws InputError if the plant has no such step.
    void perturb(double delta_V);
    // Sensor noise: each conversion of the plant's channel (ADC5) sees the plant's voltage plus a uniform
    // pseudo-random offset in +-lsb LSB (1 LSB = 5 V / 1024), before quantisation; seed picks the stream
    // (std::mt19937), so the same seed gives the same run. 0 (the default): none.
    void set_adc_noise(double lsb, uint32_t seed);
    void set_setpoint_voltage(double volts);  // the potentiometer on ADC4

    void start();        // EEPROM file loaded, power-on reset
    void power_cycle();  // EEPROM saved to its file, power-on reset of the AVR and the LCD (EEPROM, flash kept)
    void save_eeprom() const;
    bool run_until(double t_s) { return sim_.run_until(t_s); }

    // Recording (on by default) feeds trace() and write_vcd(); long interactive runs may turn it off.
    void set_recording(bool on) { recording_ = on; }
    // The trace from t = 0 to now at step dt.
    std::vector<TraceRow> trace(double dt_s = 0.001) const;
    void write_vcd(const std::string& path, double dt_s = 0.001) const;

private:
    void parse_data_line(double t, const std::string& line);

    BoardOptions opt_;
    Simulator sim_;
    std::unique_ptr<PwmOutput> pwm_;
    std::unique_ptr<AdcFeed> adc_;
    std::unique_ptr<Uart> uart_;
    std::unique_ptr<Eeprom> eeprom_;
    std::unique_ptr<Lcd> lcd_;
    std::unique_ptr<Buttons> buttons_;
    std::unique_ptr<psdesign::Plant> plant_, initial_plant_;
    bool load_on_ = false, recording_ = true;
    double w_V_, m_V_;

    struct Edge { uint64_t cycle; bool level; };
    struct Load { double t; bool on; double ohms; };
    struct Perturbation { double t, delta_V; };
    struct Sample { double t; uint16_t code; };
    struct Report { double t, w, m; };
    std::vector<Edge> edges_;
    std::vector<Load> loads_;
    std::vector<Perturbation> perturbations_;
    double noise_V_ = 0.0;  // half-width of the ADC5 noise
    std::mt19937 noise_rng_;
    std::vector<Sample> samples_;
    std::vector<Report> reports_;
};

}  // namespace pssim
