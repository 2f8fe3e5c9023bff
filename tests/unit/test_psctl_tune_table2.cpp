// `psctl tune --ts`: Bengtsson's Table 2 in his own units (10-bit ADC counts over 16-bit PWM counts) from
// a step of an exactly integrated FOPDT plant, the same lines `psctl design zn` prints, and the shell
// commands for the board with the firmware's verdict on them.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "psdesign/linear_plant.hpp"
#include "run_command.hpp"

namespace {

using nlohmann::json;

// Bengtsson §3.1: ADC 621 -> 809 counts for PWM 13107 -> 39322 counts, so K = 188/26215 counts/count;
// in volts (both over 0 .. 5 V) that is 64 times as much, 0.459 V/V.
constexpr double kBengtssonGainCounts = 188.0 / 26215.0;
constexpr double kBengtssonGainVolts = kBengtssonGainCounts * 65536.0 / 1024.0;

std::string temp_path(const std::string& name) { return "/tmp/psctl-t2-" + std::to_string(getpid()) + "-" + name; }

testsupport::CommandResult psctl(const std::string& args, bool with_stderr = false) {
    return testsupport::run_command(std::string(PSCTL_BIN) + " " + args, with_stderr);
}

// A step record of K e^(-L s)/(T s + 1): u0 until t_step, then u1, a sample every ts (as psctl step writes it).
std::string write_fopdt_csv(double k, double l, double t, double u0, double u1, double ts = 1.0) {
    auto p = psdesign::LinearPlant::fopdt(k, l, t);
    const double t_step = 20, duration = 500;
    const std::string path = temp_path("step.csv");
    std::ofstream f(path);
    f << "t_s,u_V,y_V\n";
    p.set_input(0, u0);
    const double t0 = 10 * t;  // at rest at u0 before the record starts
    bool stepped = false;
    for (int i = 0; i * ts <= duration; ++i) {
        const double ti = i * ts;
        if (!stepped && ti >= t_step) p.set_input(t0 + ti, u1), stepped = true;
        f << ti << "," << (stepped ? u1 : u0) << "," << p.output(t0 + ti) << "\n";
    }
    return path;
}

json tune_json(const std::string& csv, const std::string& extra) {
    const auto r = psctl("tune --csv " + csv + " --model fopdt --json " + extra);
    EXPECT_EQ(r.status, 0) << r.out;
    return r.status == 0 ? json::parse(r.out) : json::object();
}

// The lines from "Integer algorithms" on, up to an empty line or the end.
std::string table2_block(const std::string& out) {
    const size_t from = out.find("Integer algorithms");
    if (from == std::string::npos) return "";
    const size_t to = out.find("\n\n", from);
    return out.substr(from, to == std::string::npos ? std::string::npos : to - from);
}

}  // namespace

// The heating plant of Bengtsson §3.1 measured as a user would (1 V -> 3 V, 20 % -> 60 % duty): his
// Table 2 with the Euler PI sum coefficient 227 (the paper misprints 277), in his counts.
TEST(PsctlTuneTable2, BengtssonsPlantGivesTable2InHisCountsWith227) {
    const std::string csv = write_fopdt_csv(kBengtssonGainVolts, 9, 100, 1.0, 3.0);
    const json j = tune_json(csv, "--ts 4.4");
    ASSERT_TRUE(j.contains("table2")) << j.dump(2);
    const auto& t = j["table2"];
    EXPECT_EQ(t["ts_s"].get<double>(), 4.4);
    EXPECT_EQ(t["adc_bits"].get<int>(), 10);
    EXPECT_EQ(t["pwm_bits"].get<int>(), 16);
    EXPECT_NEAR(t["gain_counts"].get<double>(), kBengtssonGainCounts, kBengtssonGainCounts * 1e-3);
    EXPECT_NEAR(t["euler_pi"]["kp"].get<double>(), 1394.4, 1394.4 * 1e-3);  // Table 1's PI Kp in counts
    EXPECT_EQ(std::lround(t["euler_pi"]["kp"].get<double>()), 1394);
    EXPECT_EQ(std::lround(t["euler_pi"]["ki"].get<double>()), 227);  // not 277
    EXPECT_NEAR(t["euler_pid"]["ki"].get<double>(), 454.5, 454.5 * 1e-3);  // the paper's 455, half a count off
    EXPECT_EQ(std::lround(t["bilinear_pi"]["b0"].get<double>()), 1508);
    EXPECT_EQ(std::lround(t["bilinear_pid"]["b1"].get<double>()), -7151);
    // and the same numbers as `psctl design zn` for the fitted gain in counts
    char args[160];
    std::snprintf(args, sizeof args, "design zn --gain %.17g --deadtime %.17g --timeconst %.17g --ts 4.4 --json",
                  t["gain_counts"].get<double>(), j["fit"]["l_s"].get<double>(), j["fit"]["t_s"].get<double>());
    const auto zn = psctl(args);
    ASSERT_EQ(zn.status, 0) << zn.out;
    const json d = json::parse(zn.out);
    for (const char* law : {"euler_pi", "euler_pid", "bilinear_pi", "bilinear_pid"})
        for (const auto& [name, value] : d[law].items())
            EXPECT_NEAR(t[law][name].get<double>(), value.get<double>(), 1e-9 * std::fabs(value.get<double>()))
                << law << " " << name;
    std::remove(csv.c_str());
}

// The text: the Table 2 lines are exactly those `psctl design zn` prints for the fitted values, and tune
// names that command (with its numbers to 6 digits: the same integers).
TEST(PsctlTuneTable2, TextPrintsTheLinesOfDesignZn) {
    const std::string csv = write_fopdt_csv(kBengtssonGainVolts, 9, 100, 1.0, 3.0);
    const auto r = psctl("tune --csv " + csv + " --model fopdt --ts 4.4");
    ASSERT_EQ(r.status, 0) << r.out;
    EXPECT_NE(r.out.find("Ziegler-Nichols step response (Bengtsson Table 1):"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("  Euler PI      u = 1394 e + 227 sum(e)   "), std::string::npos) << r.out;
    const json j = tune_json(csv, "--ts 4.4");
    char args[160];
    std::snprintf(args, sizeof args, "design zn --gain %.17g --deadtime %.17g --timeconst %.17g --ts 4.4",
                  j["table2"]["gain_counts"].get<double>(), j["fit"]["l_s"].get<double>(), j["fit"]["t_s"].get<double>());
    const auto zn = psctl(args);
    ASSERT_EQ(zn.status, 0) << args;
    EXPECT_FALSE(table2_block(r.out).empty());
    EXPECT_EQ(table2_block(r.out) + "\n", table2_block(zn.out)) << args;
    const size_t cmd = r.out.find("(psctl design zn --gain 0.00717");
    ASSERT_NE(cmd, std::string::npos) << r.out;
    const auto named = psctl(r.out.substr(cmd + 7, r.out.find(')', cmd) - cmd - 7));
    EXPECT_NE(named.out.find("  Euler PI      u = 1394 e + 227 sum(e)   "), std::string::npos) << named.out;
    std::remove(csv.c_str());
}

// K in counts is K in volts times 2^adc_bits / 2^pwm_bits: with equal resolutions the counts are volts.
TEST(PsctlTuneTable2, GainInCountsFollowsTheResolutions) {
    const std::string csv = write_fopdt_csv(0.8, 5, 60, 0.5, 2.5);
    const json a = tune_json(csv, "--ts 2");
    const json b = tune_json(csv, "--ts 2 --adc-bits 12 --pwm-bits 8");
    const json c = tune_json(csv, "--ts 2 --pwm-bits 10");
    const double k = a["fit"]["k"];
    EXPECT_NEAR(k, 0.8, 1e-3);
    EXPECT_DOUBLE_EQ(a["table2"]["gain_counts"].get<double>(), k / 64);
    EXPECT_DOUBLE_EQ(b["table2"]["gain_counts"].get<double>(), k * 16);
    EXPECT_DOUBLE_EQ(c["table2"]["gain_counts"].get<double>(), k);
    // same LSB on both sides: Table 2's gains are Table 1's in V/V
    EXPECT_NEAR(c["table2"]["euler_pi"]["kp"].get<double>(), c["zn_pi"]["kp"].get<double>(), 1e-12);
    EXPECT_NEAR(a["table2"]["euler_pi"]["kp"].get<double>(), 64 * c["zn_pi"]["kp"].get<double>(), 1e-9);
    // T_s scales the sum coefficient: ki = kp Ts / Ti
    EXPECT_NEAR(c["table2"]["euler_pi"]["ki"].get<double>(),
                c["zn_pi"]["kp"].get<double>() * 2 / c["zn_pi"]["ti_s"].get<double>(), 1e-9);
    std::remove(csv.c_str());
}

// The shell commands: the board's units (kr = Kp in V/V), kr last, and the firmware's own verdict. On
// Bengtsson's plant Kp = 21.8 V/V is beyond the fixed-point headroom (2 kr + ki <= 31 for a PI).
TEST(PsctlTuneTable2, FirmwareCommandsInVoltsWithTheFirmwaresVerdict) {
    std::string csv = write_fopdt_csv(kBengtssonGainVolts, 9, 100, 1.0, 3.0);
    json j = tune_json(csv, "--ts 4.4");
    ASSERT_TRUE(j.contains("firmware"));
    const auto& epi = j["firmware"]["euler-pi"];
    ASSERT_EQ(epi["commands"].size(), 4u) << epi.dump();
    EXPECT_EQ(epi["commands"][0], "set algo euler-pi");
    EXPECT_EQ(epi["commands"][1], "set tv 4.4");
    const std::string ti = epi["commands"][2];
    ASSERT_EQ(ti.rfind("set ti ", 0), 0u) << ti;
    EXPECT_NEAR(std::stod(ti.substr(7)), 27, 0.005);  // 3 L, to the ms the firmware keeps
    const std::string kr = epi["commands"][3];
    ASSERT_EQ(kr.rfind("set kr ", 0), 0u) << kr;
    EXPECT_NEAR(std::stod(kr.substr(7)), j["zn_pi"]["kp"].get<double>(), 0.0005);
    EXPECT_NEAR(std::stod(kr.substr(7)), 21.787, 0.02);
    // K_P = 22 V/V runs with the error clamped to 512 counts (lib/pscontrol coefficients.hpp, e_max)
    EXPECT_TRUE(epi["accepted"].get<bool>()) << epi.dump();
    EXPECT_FALSE(epi.contains("refusal"));
    for (const char* law : {"euler-pid", "bilinear-pi", "bilinear-pid"})
        EXPECT_TRUE(j["firmware"][law]["accepted"].get<bool>()) << law << j["firmware"].dump(2);
    const auto& bpid = j["firmware"]["bilinear-pid"];
    ASSERT_EQ(bpid["commands"].size(), 5u);
    EXPECT_EQ(bpid["commands"][3].get<std::string>().rfind("set td 4.5", 0), 0u) << bpid.dump();
    std::remove(csv.c_str());

    // the same plant sampled at 1 s: T_D / T_s = 4.5 puts the PIDs' derivative beyond what the fixed point
    // can run at any error clamp (the PI laws fit)
    csv = write_fopdt_csv(kBengtssonGainVolts, 9, 100, 1.0, 3.0);
    j = tune_json(csv, "--ts 1");
    EXPECT_TRUE(j["firmware"]["euler-pi"]["accepted"].get<bool>()) << j["firmware"].dump(2);
    EXPECT_FALSE(j["firmware"]["euler-pi"].contains("refusal"));
    EXPECT_TRUE(j["firmware"]["bilinear-pi"]["accepted"].get<bool>());
    EXPECT_EQ(j["firmware"]["euler-pid"]["refusal"], "gain too high for fixed point");
    const auto text = psctl("tune --csv " + csv + " --model fopdt --ts 1").out;
    const size_t line = text.find("  euler-pi:     set algo euler-pi; set tv 1; set ti ");
    ASSERT_NE(line, std::string::npos) << text;
    EXPECT_EQ(text.find("\n", line) + 1, text.find("  euler-pid:    set algo euler-pid;")) << text;  // no refusal

    // a gain of 100 V/V is beyond kr's range, a T_s of 12 s beyond tv's: the reason by name
    j = tune_json(csv, "--ts 12");
    EXPECT_EQ(j["firmware"]["euler-pi"]["refusal"], "tv = 12: out of range (0.005 .. 10.000)");
    std::remove(csv.c_str());
    csv = write_fopdt_csv(0.1, 9, 100, 1.0, 3.0);
    j = tune_json(csv, "--ts 4.4");
    const std::string r = j["firmware"]["euler-pi"]["refusal"];
    EXPECT_EQ(r.rfind("kr = 100", 0), 0u) << r;
    EXPECT_NE(r.find(": out of range (0.000 .. 30.000)"), std::string::npos) << r;
    std::remove(csv.c_str());
}

TEST(PsctlTuneTable2, WithoutTsTheOutputIsAsBefore) {
    const std::string csv = write_fopdt_csv(kBengtssonGainVolts, 9, 100, 1.0, 3.0);
    const json j = tune_json(csv, "");
    EXPECT_TRUE(j.contains("zn_pi"));
    EXPECT_FALSE(j.contains("table2"));
    EXPECT_FALSE(j.contains("firmware"));
    const auto r = psctl("tune --csv " + csv + " --model fopdt");
    ASSERT_EQ(r.status, 0);
    EXPECT_NE(r.out.find("  integer coefficients: psctl design zn --gain 0.458"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("Integer algorithms"), std::string::npos);
    EXPECT_EQ(r.out.find("set algo"), std::string::npos);
    std::remove(csv.c_str());
}

TEST(PsctlTuneTable2, BadTsIsRefusedWithAReason) {
    const std::string csv = write_fopdt_csv(kBengtssonGainVolts, 9, 100, 1.0, 3.0);
    auto r = psctl("tune --csv " + csv + " --ts 4.4", true);  // first-order: no dead time, no Ziegler-Nichols
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.out.find("psctl: --ts: Bengtsson's Table 2 needs the dead time of a fit with --model fopdt"),
              std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("fit of"), std::string::npos) << r.out;  // refused before anything is printed
    r = psctl("tune --csv " + csv + " --model fopdt --ts 0", true);
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.out.find("psctl: --ts: 0 is not a positive number"), std::string::npos) << r.out;
    r = psctl("tune --csv " + csv + " --model fopdt --ts -4.4", true);
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.out.find("is not a positive number"), std::string::npos) << r.out;
    r = psctl("tune --csv " + csv + " --model fopdt --ts abc", true);
    EXPECT_EQ(r.status, 2);
    r = psctl("tune --csv " + csv + " --model fopdt --pwm-bits 12", true);  // --pwm-bits means nothing without --ts
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.out.find("--pwm-bits requires --ts"), std::string::npos) << r.out;
    r = psctl("tune --csv " + csv + " --model fopdt --ts 4.4 --pwm-bits 0", true);
    EXPECT_EQ(r.status, 2);
    std::remove(csv.c_str());
}
