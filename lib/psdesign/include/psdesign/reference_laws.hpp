// Double-precision reference implementations of the five laws, written straight from the papers'
// equations, independent of lib/pscontrol's fixed-point code. Tests compare the two; the closed-loop
// reference simulation uses them. Signals are in any unit (counts or volts); limits in the same unit.
#pragma once

namespace psdesign {

struct Limits {
    double lo;
    double hi;
};

// Exact coefficients from physical parameters (the double twin of pscontrol's integer design_*).
struct PsRef { double kp, ki; };                 // m += kp (e - e1) + ki e1
struct EulerRef { double kp, ki, kd; };          // u = kp e + I + kd (e - e1), I += ki e
struct RecursiveRef { int a1, a2; double b0, b1, b2; };
PsRef ps_coefficients(double kp, double ti, double ts);
EulerRef euler_coefficients(double kp, double ti, double td, double ts, bool with_derivative);
RecursiveRef bilinear_coefficients(double kp, double ti, double td, double ts, bool with_derivative);

// Anti-windup (anti_windup = true): the PS and recursive laws store the clamped output as their state;
// the Euler law re-sets its running sum while saturated to I = u_limit - P - D (back-calculation onto
// the limit), which is what pscontrol's differenced Euler law does.
// anti_windup = false gives the textbook law with the same output clamp but an unlimited state: the
// baseline the ARW tests compare against.
class RefPs {
public:
    RefPs(PsRef c, Limits l, bool anti_windup = true) : c_(c), l_(l), arw_(anti_windup) {}
    double step(double e);
    void track(double u, double e) { m_ = u; e1_ = e; }
    double output() const { return clamp(m_); }

private:
    double clamp(double v) const { return v < l_.lo ? l_.lo : (v > l_.hi ? l_.hi : v); }
    PsRef c_;
    Limits l_;
    bool arw_;
    double m_ = 0, e1_ = 0;
};

class RefEuler {
public:
    RefEuler(EulerRef c, Limits l, bool anti_windup = true) : c_(c), l_(l), arw_(anti_windup) {}
    double step(double e);
    void track(double u, double e) { i_ = u - c_.kp * e; e1_ = e; }

private:
    EulerRef c_;
    Limits l_;
    bool arw_;
    double i_ = 0, e1_ = 0;
};

class RefRecursive {
public:
    RefRecursive(RecursiveRef c, Limits l, bool anti_windup = true) : c_(c), l_(l), arw_(anti_windup) {}
    double step(double e);
    void track(double u, double e) { u1_ = u2_ = u; e1_ = e2_ = e; }

private:
    RecursiveRef c_;
    Limits l_;
    bool arw_;
    double u1_ = 0, u2_ = 0, e1_ = 0, e2_ = 0;
};

}  // namespace psdesign
