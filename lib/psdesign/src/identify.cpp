#include "psdesign/identify.hpp"

#include <Eigen/Dense>
#include <unsupported/Eigen/NonLinearOptimization>
#include <unsupported/Eigen/NumericalDiff>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace psdesign {
namespace {

// Residuals of y(t) = y0 + K du (1 - exp(-(t - t_step - L) / T)) for t > t_step + L, else y0, over the
// samples from the step on. Parameters: K, T (and L).
struct Residuals {
    using Scalar = double;
    using InputType = Eigen::VectorXd;
    using ValueType = Eigen::VectorXd;
    using JacobianType = Eigen::MatrixXd;
    enum { InputsAtCompileTime = Eigen::Dynamic, ValuesAtCompileTime = Eigen::Dynamic };

    const std::vector<double>& t;
    const std::vector<double>& y;
    size_t from;
    double y0, du, t_step;
    bool dead_time;

    int inputs() const { return dead_time ? 3 : 2; }
    int values() const { return int(t.size() - from); }
    int operator()(const Eigen::VectorXd& p, Eigen::VectorXd& f) const {
        const double k = p[0], tc = std::max(p[1], 1e-9), l = dead_time ? std::max(p[2], 0.0) : 0.0;
        for (size_t i = from; i < t.size(); ++i) {
            const double s = t[i] - t_step - l;
            const double m = s > 0 ? y0 + k * du * (1 - std::exp(-s / tc)) : y0;
            f[int(i - from)] = y[i] - m;
        }
        return 0;
    }
};

}  // namespace

double model_response(const StepFit& f, double t) {
    const double s = t - f.t_step - f.l;
    return s > 0 ? f.y0 + f.k * (f.u1 - f.u0) * (1 - std::exp(-s / f.t)) : f.y0;
}

StepFit fit_step(const StepRecord& r, ModelKind model) {
    const size_t n = r.t.size();
    if (n < 10 || r.u.size() != n || r.y.size() != n)
        throw std::invalid_argument("the record needs at least 10 rows of t, u and y");
    // the step: u changes once, between a constant u0 and a constant u1
    size_t step = 0;
    for (size_t i = 1; i < n; ++i)
        if (r.u[i] != r.u[i - 1]) {
            if (step) throw std::invalid_argument("the input changes more than once: not a single step");
            step = i;
        }
    if (!step) throw std::invalid_argument("the input never changes: no step in the record");
    if (step < 2) throw std::invalid_argument("no samples before the step (needed for y0)");
    if (n - step < 8) throw std::invalid_argument("fewer than 8 samples after the step");
    StepFit f;
    f.model = model;
    f.u0 = r.u[step - 1];
    f.u1 = r.u[step];
    f.t_step = r.t[step];
    for (size_t i = 0; i < step; ++i) f.y0 += r.y[i];
    f.y0 /= double(step);
    const double du = f.u1 - f.u0;

    // start: the gain from the last quarter, T and L from the 28 % and 63 % crossings (two-point method)
    double y_end = 0;
    const size_t tail = std::max<size_t>(1, (n - step) / 4);
    for (size_t i = n - tail; i < n; ++i) y_end += r.y[i];
    y_end /= double(tail);
    const double k0 = (y_end - f.y0) / du;
    auto crossing = [&](double frac) {
        const double level = f.y0 + frac * (y_end - f.y0);
        for (size_t i = step; i < n; ++i)
            if ((y_end - f.y0) * (r.y[i] - level) >= 0) return r.t[i] - f.t_step;
        return r.t[n - 1] - f.t_step;
    };
    const double t28 = crossing(0.283), t63 = crossing(0.632);
    double t0 = std::max(1.5 * (t63 - t28), 1e-3), l0 = std::max(t63 - t0, 0.0);
    if (model == ModelKind::first_order) t0 = std::max(t63, 1e-3);

    Residuals res{r.t, r.y, step, f.y0, du, f.t_step, model == ModelKind::fopdt};
    Eigen::VectorXd p(res.inputs());
    p[0] = k0;
    p[1] = t0;
    if (model == ModelKind::fopdt) p[2] = l0;
    Eigen::NumericalDiff<Residuals> numeric(res);
    Eigen::LevenbergMarquardt<Eigen::NumericalDiff<Residuals>> lm(numeric);
    lm.parameters.xtol = 1e-12;
    lm.parameters.ftol = 1e-12;
    lm.parameters.maxfev = 4000;
    lm.minimize(p);
    f.k = p[0];
    f.t = std::max(p[1], 1e-9);
    f.l = model == ModelKind::fopdt ? std::max(p[2], 0.0) : 0.0;

    // quality over the whole record
    double sse = 0, mean = 0, dev = 0, dev_model = 0;
    for (size_t i = 0; i < n; ++i) mean += r.y[i];
    mean /= double(n);
    for (size_t i = 0; i < n; ++i) {
        const double e = r.y[i] - model_response(f, r.t[i]);
        sse += e * e;
        dev_model += e * e;
        dev += (r.y[i] - mean) * (r.y[i] - mean);
    }
    f.samples = int(n);
    f.rms_residual = std::sqrt(sse / double(n));
    f.fit_pct = dev > 0 ? 100.0 * (1.0 - std::sqrt(dev_model / dev)) : 0.0;
    return f;
}

}  // namespace psdesign
