#include "psdesign/rc_plant.hpp"

#include <cmath>
#include <stdexcept>

namespace psdesign {

RcPlant::RcPlant(double r_ohm, double c_farad, double y0) : r_(r_ohm), c_(c_farad), y_(y0) {
    if (!(r_ohm > 0) || !(c_farad > 0)) throw std::invalid_argument("RcPlant: R and C must be positive");
}

double RcPlant::gain() const { return load_ > 0 ? load_ / (r_ + load_) : 1.0; }

double RcPlant::time_constant() const { return load_ > 0 ? c_ * r_ * load_ / (r_ + load_) : c_ * r_; }

double RcPlant::predict(double t) const {
    const double target = gain() * u_;
    return target + (y_ - target) * std::exp(-(t - t_) / time_constant());
}

double RcPlant::output(double t) {
    if (t > t_) {
        y_ = predict(t);
        t_ = t;
    }
    return y_;
}

void RcPlant::set_input(double t, double u) {
    output(t);
    u_ = u;
}

void RcPlant::set_load(double t, bool on, double ohms) {
    if (on && !(ohms > 0)) throw std::invalid_argument("RcPlant: the load must be positive");
    output(t);
    load_ = on ? ohms : 0.0;
}

bool RcPlant::perturb(double t, double delta_out) {
    output(t);
    y_ += delta_out;
    return true;
}

}  // namespace psdesign
