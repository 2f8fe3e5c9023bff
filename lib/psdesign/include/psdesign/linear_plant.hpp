// A general linear plant dx/dt = A x + B u(t - L), y = C x + D u(t - L), with an optional transport delay
// L. Between input changes it is integrated exactly with the matrix exponential of [[A, B], [0, 0]] h
// (cached per interval length h, since PWM intervals repeat), so second-order plants and Bengtsson's
// first-order-plus-dead-time heating plant are models, not code.
#pragma once
#include <Eigen/Dense>
#include <deque>
#include <map>
#include <utility>

#include "psdesign/plant.hpp"

namespace psdesign {

class LinearPlant : public Plant {
public:
    LinearPlant(Eigen::MatrixXd a, Eigen::VectorXd b, Eigen::RowVectorXd c, double d = 0.0,
                double delay_s = 0.0);

    // K / (T s + 1)
    static LinearPlant first_order(double k, double t);
    // K e^{-L s} / (T s + 1)  (Bengtsson's heating plant: K, L = 9 s, T = 100 s)
    static LinearPlant fopdt(double k, double l, double t);
    // K wn^2 / (s^2 + 2 zeta wn s + wn^2)
    static LinearPlant second_order(double k, double wn, double zeta);

    void set_input(double t, double u) override;
    double output(double t) override;
    double predict(double t) const override;
    std::unique_ptr<Plant> clone() const override { return std::make_unique<LinearPlant>(*this); }
    // x += delta C^T / (C C^T): the smallest state shift that moves y by delta; the rest is the plant's own
    // response (a first-order plant decays back with its T). false if C = 0.
    bool perturb(double t, double delta_out) override;

    // At rest with the input u held since ever (before any set_input): x = -A^-1 B u, and the dead-time
    // line full of u, so the output stays at its steady value until the input changes. Throws if A is
    // singular (an integrator has no rest state).
    void hold(double u);

    size_t cached_intervals() const { return cache_.size(); }

private:
    using Step = std::pair<Eigen::MatrixXd, Eigen::VectorXd>;  // x(t+h) = Ad x + Bd u
    const Step& step_for(double h) const;
    void advance_to(double t);  // applies delayed inputs that fall due on the way

    Eigen::MatrixXd a_;
    Eigen::VectorXd b_;
    Eigen::RowVectorXd c_;
    double d_, delay_;
    Eigen::VectorXd x_;
    double t_ = 0.0, u_now_ = 0.0;                    // the input acting on the state now
    std::deque<std::pair<double, double>> pending_;    // (time it acts, value) after the delay
    mutable std::map<long long, Step> cache_;          // key: h in ns
};

}  // namespace psdesign
