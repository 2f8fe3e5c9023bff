// Ziegler-Nichols step-response tuning (Bengtsson eq. 3, Table 1) and the coefficients of Bengtsson's
// four integer algorithms (Table 2), in double precision on the host.
#pragma once

namespace psdesign {

// Open-loop gain from a step: K = (y_inf - y0) / (u_inf - u0)  (Bengtsson eq. 3), any consistent units.
double step_gain(double y0, double y_inf, double u0, double u_inf);

struct PidTuning {
    double kp;
    double ti;  // s
    double td;  // s, 0 for PI
};

// Table 1: PI: Kp = 0.9 T / (K L), Ti = 3 L.  PID: Kp = 1.2 T / (K L), Ti = 2 L, Td = L / 2.
PidTuning zn_pi(double k, double l, double t);
PidTuning zn_pid(double k, double l, double t);

// Table 2 coefficient sets for sample time ts (the units of u per unit of e follow K's units).
struct EulerPiCoefficients { double kp, ki; };            // u = kp e + ki sum(e)                  (eq. 8)
struct EulerPidCoefficients { double kp, ki, kd; };       // + kd (e_n - e_n-1)                     (eq. 9)
struct BilinearPiCoefficients { double b0, b1; };         // u = u_n-1 + b0 e_n + b1 e_n-1          (eq. 20)
struct BilinearPidCoefficients { double b0, b1, b2; };    // u = u_n-2 + b0 e_n + b1 e_n-1 + b2 e_n-2 (eq. 21)

EulerPiCoefficients euler_pi(const PidTuning& p, double ts);
EulerPidCoefficients euler_pid(const PidTuning& p, double ts);
BilinearPiCoefficients bilinear_pi(const PidTuning& p, double ts);
BilinearPidCoefficients bilinear_pid(const PidTuning& p, double ts);

}  // namespace psdesign
