#include "pssim/board.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "../../avr/board/board_map.hpp"
#include "psdesign/rc_plant.hpp"
#include "pssim/vcd.hpp"

namespace pssim {

namespace {
constexpr double kHigh = board::kAdcRefMillivolts / 1000.0;  // the pin drives 0 / 5 V
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

Board::Board(const BoardOptions& o) : opt_(o), sim_(board::kCpuHz, resolve_mcu(o.mcu, o.application, o.bootloader)), w_V_(kNaN), m_V_(kNaN) {
    if (!o.application.empty()) sim_.load_application(o.application);
    if (!o.bootloader.empty()) sim_.load_bootloader(o.bootloader);
    if (o.application.empty() && o.bootloader.empty()) throw InputError("no image to run (no firmware, no bootloader)");
    if (o.fuses) sim_.set_fuses(*o.fuses);
    pwm_ = std::make_unique<PwmOutput>(sim_, o.strict);
    adc_ = std::make_unique<AdcFeed>(sim_);
    uart_ = std::make_unique<Uart>(sim_, board::kUartBaud);
    eeprom_ = std::make_unique<Eeprom>(sim_);
    lcd_ = std::make_unique<Lcd>(sim_);
    buttons_ = std::make_unique<Buttons>(sim_);
    plant_ = std::make_unique<psdesign::RcPlant>(board::kPlantR, board::kPlantC);
    pwm_->on_edge([this](uint64_t cycle, bool level) {
        plant_->set_input(sim_.cycles_to_seconds(cycle), level ? kHigh : 0.0);
        if (recording_) edges_.push_back({cycle, level});
    });
    adc_->set_source(board::kPlantAdcChannel, [this](double t) {
        double v = plant_->predict(t);
        if (noise_V_ > 0) {
            // uniform in (-1, 1) from the 32-bit draw itself: mt19937's stream is fixed by the standard,
            // the distributions' mapping is not
            const double r = (double(noise_rng_()) + 0.5) / 4294967296.0;
            v += noise_V_ * (2.0 * r - 1.0);
        }
        return v;
    });
    adc_->on_sample([this](uint8_t ch, double t, uint16_t code) {
        if (recording_ && ch == board::kPlantAdcChannel) samples_.push_back({t, code});
    });
    uart_->on_line([this](double t, const std::string& line) { parse_data_line(t, line); });
}

Board::~Board() = default;

void Board::use_plant(std::unique_ptr<psdesign::Plant> p) { plant_ = std::move(p); }

void Board::set_load(bool on, double ohms) {
    plant_->set_load(sim_.time(), on, ohms);
    load_on_ = on;
    if (recording_) loads_.push_back({sim_.time(), on, ohms});
}

void Board::perturb(double delta_V) {
    if (!plant_->perturb(sim_.time(), delta_V)) throw InputError("this plant has no output step (perturb)");
    if (recording_) perturbations_.push_back({sim_.time(), delta_V});
}

void Board::set_adc_noise(double lsb, uint32_t seed) {
    if (!(lsb >= 0) || !std::isfinite(lsb)) throw InputError("--adc-noise: the noise must be a finite number >= 0 LSB");
    noise_V_ = lsb * kHigh / 1024.0;
    noise_rng_.seed(seed);
}

void Board::set_setpoint_voltage(double volts) { adc_->set_constant(board::kSetpointAdcChannel, volts); }

void Board::start() {
    if (!opt_.eeprom_file.empty()) eeprom_->load_file(opt_.eeprom_file);
    initial_plant_ = plant_->clone();
    sim_.power_on();
    lcd_->power_on();
}

void Board::save_eeprom() const {
    if (!opt_.eeprom_file.empty()) eeprom_->save_file(opt_.eeprom_file);
}

void Board::power_cycle() {
    save_eeprom();
    sim_.power_on();
    lcd_->power_on();
}

// Data lines are label:value pairs (Arduino Serial Plotter style); w and m are in mV.
void Board::parse_data_line(double t, const std::string& line) {
    auto field = [&line](const char* label, double& out) {
        const std::string key = std::string(label) + ":";
        for (size_t pos = line.find(key); pos != std::string::npos; pos = line.find(key, pos + 1)) {
            if (pos != 0 && line[pos - 1] != ',' && line[pos - 1] != ' ' && line[pos - 1] != '\t') continue;
            char* end = nullptr;
            const double v = std::strtod(line.c_str() + pos + key.size(), &end);
            if (end != line.c_str() + pos + key.size()) out = v / 1000.0;
            return true;
        }
        return false;
    };
    const bool w = field("w", w_V_), m = field("m", m_V_);
    if ((w || m) && recording_) reports_.push_back({t, w_V_, m_V_});
}

std::vector<TraceRow> Board::trace(double dt_s) const {
    std::vector<TraceRow> rows;
    if (!initial_plant_) return rows;
    auto plant = initial_plant_->clone();
    const double f = sim_.frequency();
    const double end = sim_.time();
    size_t ie = 0, il = 0, ip = 0, is = 0, ir = 0;
    uint64_t rise = 0, prev_rise = 0, fall = 0, high = 0;
    bool level = false, load = false;
    uint16_t code = 0;
    double w = kNaN, m = kNaN;
    rows.reserve(size_t(end / dt_s) + 1);
    for (long k = 0;; ++k) {
        const double t = k * dt_s;
        if (t > end + 1e-12) break;
        // apply, in time order, every edge, load change and perturbation up to t (an edge at the same
        // instant first: the live run applied events after running up to their time)
        while (true) {
            const double te = ie < edges_.size() ? edges_[ie].cycle / f : 1e300;
            const double tl = il < loads_.size() ? loads_[il].t : 1e300;
            const double tp = ip < perturbations_.size() ? perturbations_[ip].t : 1e300;
            if (std::min({te, tl, tp}) > t) break;
            if (tp < te && tp < tl) {
                const Perturbation& p = perturbations_[ip++];
                plant->perturb(p.t, p.delta_V);
            } else if (te <= tl) {
                const Edge& e = edges_[ie++];
                plant->set_input(te, e.level ? kHigh : 0.0);
                if (e.level) {
                    if (rise) high = fall > rise ? fall - rise : 0;
                    prev_rise = rise;
                    rise = e.cycle;
                } else {
                    fall = e.cycle;
                }
                level = e.level;
            } else {
                const Load& l = loads_[il++];
                plant->set_load(l.t, l.on, l.ohms);
                load = l.on;
            }
        }
        while (is < samples_.size() && samples_[is].t <= t) code = samples_[is++].code;
        while (ir < reports_.size() && reports_[ir].t <= t) {
            w = reports_[ir].w;
            m = reports_[ir].m;
            ++ir;
        }
        // u: mean pin voltage over the last complete PWM period, the level if it stopped toggling
        double u = level ? kHigh : 0.0;
        const uint64_t now = uint64_t(t * f);
        if (prev_rise && rise > prev_rise && now - std::max(rise, fall) <= 2 * (rise - prev_rise))
            u = kHigh * double(high) / double(rise - prev_rise);
        rows.push_back({t, plant->output(t), u, code, load, w, m});
    }
    return rows;
}

void Board::write_vcd(const std::string& path, double dt_s) const {
    VcdWriter vcd(path);
    const int pin = vcd.add_wire("oc1a_pb1", 1), y = vcd.add_real("y_V"), adc = vcd.add_wire("adc5_code", 10),
              tx = vcd.add_wire("uart_tx_byte", 8), ld = vcd.add_wire("load", 1);
    const auto rows = trace(dt_s);
    const auto& bytes = uart_->transmitted();
    const double f = sim_.frequency();
    size_t ie = 0, is = 0, ib = 0, il = 0;
    for (const TraceRow& r : rows) {
        // everything up to this row, in time order
        while (true) {
            const double te = ie < edges_.size() ? edges_[ie].cycle / f : 1e300;
            const double ts = is < samples_.size() ? samples_[is].t : 1e300;
            const double tb = ib < bytes.size() ? bytes[ib].cycle / f : 1e300;
            const double tl = il < loads_.size() ? loads_[il].t : 1e300;
            const double tmin = std::min({te, ts, tb, tl});
            if (tmin > r.t_s) break;
            if (tmin == te) vcd.change(pin, te, edges_[ie++].level);
            else if (tmin == ts) vcd.change(adc, ts, samples_[is++].code);
            else if (tmin == tb) vcd.change(tx, tb, bytes[ib++].value);
            else vcd.change(ld, tl, loads_[il++].on);
        }
        vcd.change_real(y, r.t_s, r.y_V);
    }
}

}  // namespace pssim
