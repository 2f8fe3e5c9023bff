#include "psdesign/linear_plant.hpp"

#include <cmath>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>

namespace psdesign {

LinearPlant::LinearPlant(Eigen::MatrixXd a, Eigen::VectorXd b, Eigen::RowVectorXd c, double d, double delay_s)
    : a_(std::move(a)), b_(std::move(b)), c_(std::move(c)), d_(d), delay_(delay_s) {
    const auto n = a_.rows();
    if (n == 0 || a_.cols() != n || b_.size() != n || c_.size() != n)
        throw std::invalid_argument("LinearPlant: A must be n x n, B n x 1, C 1 x n");
    if (delay_s < 0) throw std::invalid_argument("LinearPlant: the delay must not be negative");
    x_ = Eigen::VectorXd::Zero(n);
}

LinearPlant LinearPlant::first_order(double k, double t) {
    // NaN passes a plain "t <= 0" test and then poisons every output: finiteness is checked too
    if (!std::isfinite(k)) throw std::invalid_argument("first_order: K must be finite");
    if (!(t > 0) || !std::isfinite(t)) throw std::invalid_argument("first_order: T must be positive and finite");
    Eigen::MatrixXd a(1, 1);
    a << -1.0 / t;
    Eigen::VectorXd b(1);
    b << k / t;
    Eigen::RowVectorXd c(1);
    c << 1.0;
    return LinearPlant(a, b, c);
}

LinearPlant LinearPlant::fopdt(double k, double l, double t) {
    LinearPlant p = first_order(k, t);
    if (!(l >= 0) || !std::isfinite(l)) throw std::invalid_argument("fopdt: L must be finite and not negative");
    p.delay_ = l;
    return p;
}

LinearPlant LinearPlant::second_order(double k, double wn, double zeta) {
    if (!std::isfinite(k) || !(wn > 0) || !std::isfinite(wn) || !(zeta >= 0) || !std::isfinite(zeta))
        throw std::invalid_argument("second_order: need a finite K, finite wn > 0 and zeta >= 0");
    Eigen::MatrixXd a(2, 2);
    a << 0.0, 1.0, -wn * wn, -2.0 * zeta * wn;
    Eigen::VectorXd b(2);
    b << 0.0, k * wn * wn;
    Eigen::RowVectorXd c(2);
    c << 1.0, 0.0;
    return LinearPlant(a, b, c);
}

const LinearPlant::Step& LinearPlant::step_for(double h) const {
    const long long key = std::llround(h * 1e9);
    auto it = cache_.find(key);
    if (it != cache_.end()) return it->second;
    if (cache_.size() > 4096) cache_.clear();  // trace steps and PWM intervals repeat; this is rare
    const auto n = a_.rows();
    Eigen::MatrixXd m = Eigen::MatrixXd::Zero(n + 1, n + 1);
    m.topLeftCorner(n, n) = a_ * h;
    m.topRightCorner(n, 1) = b_ * h;
    const Eigen::MatrixXd e = m.exp();
    return cache_.emplace(key, Step{e.topLeftCorner(n, n), e.topRightCorner(n, 1)}).first->second;
}

void LinearPlant::advance_to(double t) {
    while (t > t_) {
        const double next = pending_.empty() ? t : std::min(t, pending_.front().first);
        if (next > t_) {
            const Step& s = step_for(next - t_);
            x_ = s.first * x_ + s.second * u_now_;
            t_ = next;
        }
        while (!pending_.empty() && pending_.front().first <= t_) {
            u_now_ = pending_.front().second;
            pending_.pop_front();
        }
    }
}

void LinearPlant::set_input(double t, double u) {
    advance_to(t);
    if (delay_ > 0) {
        pending_.emplace_back(t + delay_, u);
    } else {
        u_now_ = u;
    }
}

double LinearPlant::output(double t) {
    advance_to(t);
    return (c_ * x_)(0) + d_ * u_now_;
}

double LinearPlant::predict(double t) const {
    // advance_to() on copies of the state: the delayed inputs falling due before t act on the way. (They
    // matter: at 0 % or 100 % duty the pin has no edges, so the harness asks for the ADC's sample long
    // after the plant last moved, and the dead-time line may hold several changes by then.)
    Eigen::VectorXd x = x_;
    double tt = t_, u = u_now_;
    auto due = pending_.begin();
    while (t > tt) {
        const double next = due == pending_.end() ? t : std::min(t, due->first);
        if (next > tt) {
            const Step& s = step_for(next - tt);
            x = s.first * x + s.second * u;
            tt = next;
        }
        for (; due != pending_.end() && due->first <= tt; ++due) u = due->second;
    }
    return (c_ * x)(0) + d_ * u;
}

bool LinearPlant::perturb(double t, double delta_out) {
    const double cc = c_.squaredNorm();
    if (!(cc > 0)) return false;
    advance_to(t);
    x_ += c_.transpose() * (delta_out / cc);
    return true;
}

void LinearPlant::hold(double u) {
    Eigen::FullPivLU<Eigen::MatrixXd> lu(a_);
    if (!lu.isInvertible()) throw std::invalid_argument("LinearPlant::hold: A is singular, no rest state");
    x_ = -lu.solve(b_ * u);
    u_now_ = u;        // the input acting now ...
    pending_.clear();  // ... and during the last L seconds: the delay line holds u as well
}

}  // namespace psdesign
