// Chamraz & Balogh's design rules for the sampling period (section 3.3) and the PWM period (3.5), plus the
// exact capacitor ripple of an RC low-pass driven by a PWM square wave. SI units (s, V).
#pragma once

namespace psdesign {

// (a) Shannon: the fastest closed-loop oscillation of a loop with gain K K_R = 1 has omega = 1/T, period
//     2 pi T; sampling at half that period: T_v = pi T.
double tv_shannon(double t);
// (b) empirical: T_v between T/10 and T/6.
double tv_empirical_min(double t);
double tv_empirical_max(double t);
// (d) amplitude: during T_v the output may change by at most one ADC LSB; the steepest slope of a first
//     order step of span V_ref is V_ref / T, so T_v = T * LSB / V_ref = T / 2^bits.
double tv_amplitude(double t, int adc_bits);
// (e) T_v <= 0.22 T_w for a desired control dynamics T_w (epsilon = 1: < 1 % overshoot).
double tv_dynamics(double tw);
// Settling time the paper predicts: 2.84 T_w + eps T_v for eps = 1, about 5 T_w for eps = 0.
double t_reg_paper(double tw, double tv, double eps);

// 3.5.1: the PWM angular frequency that suppresses the plant's corner 1/T by `factor`: T_OP = 2 pi T / factor.
double pwm_period_for_suppression(double t, double factor);

// 3.5.2, the paper's linear construction (Fig. 11) at mean output m of a span v_max:
//   (v_max - (m - D)) / (2 D) = T / (T_OP / 2)   ->   ripple 2D = 2 (v_max - m) / (4 T / T_OP - 1)
double ripple_paper(double v_max, double m, double t, double t_op);
// ... and the period that gives a peak deviation D (the paper takes D = LSB / 2):
//   T_OP = 2 T (2 D) / (v_max - m + D)
double pwm_period_for_deviation_paper(double v_max, double m, double t, double deviation);

// Exact steady-state peak-to-peak ripple of an RC (time constant t) driven by 0 / v_max with duty d and
// period t_op: v_max (1 - a^d)(1 - a^(1-d)) / (1 - a), a = exp(-t_op / t).
double ripple_exact(double v_max, double duty, double t, double t_op);
// The longest PWM period whose exact ripple at duty d is at most `ripple` (bisection on ripple_exact).
double pwm_period_for_ripple_exact(double v_max, double duty, double t, double ripple);

}  // namespace psdesign
