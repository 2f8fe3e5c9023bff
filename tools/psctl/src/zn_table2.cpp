#include "zn_table2.hpp"

#include <cmath>
#include <cstdio>

namespace psctl {

Table2 table2(const psdesign::PidTuning& pi, const psdesign::PidTuning& pid, double ts) {
    return {psdesign::euler_pi(pi, ts), psdesign::euler_pid(pid, ts), psdesign::bilinear_pi(pi, ts),
            psdesign::bilinear_pid(pid, ts)};
}

void print_table2(const Table2& t) {
    const auto& epi = t.euler_pi;
    const auto& epid = t.euler_pid;
    const auto& bpi = t.bilinear_pi;
    const auto& bpid = t.bilinear_pid;
    std::printf("Integer algorithms (Bengtsson Table 2; rounded, exact in brackets):\n");
    std::printf("  Euler PI      u = %.0f e + %.0f sum(e)                      [%.4f, %.4f]\n", std::round(epi.kp),
                std::round(epi.ki), epi.kp, epi.ki);
    std::printf("  Euler PID     u = %.0f e + %.0f sum(e) + %.0f (e - e1)        [%.4f, %.4f, %.4f]\n",
                std::round(epid.kp), std::round(epid.ki), std::round(epid.kd), epid.kp, epid.ki, epid.kd);
    std::printf("  Bilinear PI   u = u1 + %.0f e + %.0f e1                      [%.4f, %.4f]\n",
                std::round(bpi.b0), std::round(bpi.b1), bpi.b0, bpi.b1);
    std::printf("  Bilinear PID  u = u2 + %.0f e + %.0f e1 + %.0f e2            [%.4f, %.4f, %.4f]\n",
                std::round(bpid.b0), std::round(bpid.b1), std::round(bpid.b2), bpid.b0, bpid.b1, bpid.b2);
}

void add_table2_json(nlohmann::ordered_json& j, const Table2& t) {
    j["euler_pi"] = {{"kp", t.euler_pi.kp}, {"ki", t.euler_pi.ki}};
    j["euler_pid"] = {{"kp", t.euler_pid.kp}, {"ki", t.euler_pid.ki}, {"kd", t.euler_pid.kd}};
    j["bilinear_pi"] = {{"b0", t.bilinear_pi.b0}, {"b1", t.bilinear_pi.b1}};
    j["bilinear_pid"] = {{"b0", t.bilinear_pid.b0}, {"b1", t.bilinear_pid.b1}, {"b2", t.bilinear_pid.b2}};
}

}  // namespace psctl
