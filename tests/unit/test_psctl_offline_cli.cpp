// `psctl tune` and `psctl eeprom-image` end to end, offline: a step record written from an exactly
// integrated plant gives the plant back, and the EEPROM image decodes, with the firmware's own decoder,
// to exactly the parameter file.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "psapp/eeprom_layout.hpp"
#include "psdesign/linear_plant.hpp"
#include "run_command.hpp"

namespace {

std::string temp_path(const std::string& name) { return "/tmp/psctl-test-" + std::to_string(getpid()) + "-" + name; }

testsupport::CommandResult psctl(const std::string& args, bool with_stderr = false) {
    return testsupport::run_command(std::string(PSCTL_BIN) + " " + args, with_stderr);
}

// A CSV as psctl step writes it (only the columns tune reads, in another order, plus an extra one).
std::string write_step_csv(psdesign::Plant& p, double u0, double u1, double ts, double duration) {
    const std::string path = temp_path("step.csv");
    std::ofstream f(path);
    f << "n,y_V,t_s,extra,u_V\n";
    p.set_input(0, u0);
    for (int i = 0; i * ts < duration; ++i) {
        const double t = i * ts, u = t >= 1.0 ? u1 : u0;
        if (i > 0 && t >= 1.0 && (i - 1) * ts < 1.0) p.set_input(1000 + t, u1);
        f << i << "," << p.output(1000 + t) << "," << t << ",7," << u << "\n";
    }
    return path;
}

// Intel HEX data records into a byte image (0xFF where nothing is given).
std::vector<uint8_t> read_hex(const std::string& path, size_t size) {
    std::vector<uint8_t> out(size, 0xFF);
    std::ifstream f(path);
    for (std::string l; std::getline(f, l);) {
        if (l.size() < 11 || l[0] != ':') continue;
        const unsigned n = std::stoul(l.substr(1, 2), nullptr, 16), a = std::stoul(l.substr(3, 4), nullptr, 16);
        unsigned sum = n + (a >> 8) + (a & 0xFF) + std::stoul(l.substr(7, 2), nullptr, 16);
        if (l.substr(7, 2) != "00") continue;
        for (unsigned i = 0; i < n; ++i) {
            const unsigned b = std::stoul(l.substr(9 + 2 * i, 2), nullptr, 16);
            sum += b;
            if (a + i < size) out[a + i] = uint8_t(b);
        }
        EXPECT_EQ((sum + std::stoul(l.substr(9 + 2 * n, 2), nullptr, 16)) & 0xFF, 0u) << l;
    }
    return out;
}

}  // namespace

TEST(PsctlOfflineCli, TuneJsonIdentifiesTheRcAndProposesChamrazsPs) {
    auto rc = psdesign::LinearPlant::first_order(1.0, 0.5);
    const std::string csv = write_step_csv(rc, 0.5, 3.0, 0.11, 5.0);
    const auto r = psctl("tune --csv " + csv + " --json");
    ASSERT_EQ(r.status, 0) << r.out;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_NEAR(j["fit"]["k"].get<double>(), 1.0, 1e-3);
    EXPECT_NEAR(j["fit"]["t_s"].get<double>(), 0.5, 1e-3);
    // T_w = T: K_R = 1, T_I = 0.5 s, T_v = 0.11 s, Chamraz's own parameters (section 4.1)
    EXPECT_NEAR(j["ps"]["kr"].get<double>(), 1.0, 2e-3);
    EXPECT_NEAR(j["ps"]["ti_s"].get<double>(), 0.5, 1e-3);
    EXPECT_NEAR(j["ps"]["tv_s"].get<double>(), 0.11, 1e-3);
    EXPECT_FALSE(j.contains("zn_pi"));  // no dead time: no Ziegler-Nichols
    std::remove(csv.c_str());
}

TEST(PsctlOfflineCli, TuneFopdtGivesZieglerNicholsFromTheFittedModel) {
    auto p = psdesign::LinearPlant::fopdt(2.0, 0.3, 2.0);
    const std::string csv = write_step_csv(p, 0.2, 1.2, 0.02, 14.0);
    const auto r = psctl("tune --csv " + csv + " --model fopdt --json");
    ASSERT_EQ(r.status, 0) << r.out;
    const auto j = nlohmann::json::parse(r.out);
    const double k = j["fit"]["k"], l = j["fit"]["l_s"], t = j["fit"]["t_s"];
    EXPECT_NEAR(k, 2.0, 0.02);
    EXPECT_NEAR(l, 0.3, 0.015);
    EXPECT_NEAR(t, 2.0, 0.04);
    EXPECT_NEAR(j["zn_pi"]["kp"].get<double>(), 0.9 * t / (k * l), 1e-9);  // Table 1 on the fitted values
    EXPECT_NEAR(j["zn_pid"]["td_s"].get<double>(), l / 2, 1e-9);
    std::remove(csv.c_str());
}

TEST(PsctlOfflineCli, TuneRefusesACsvWithoutAStep) {
    const std::string csv = temp_path("flat.csv");
    std::ofstream(csv) << "t_s,u_V,y_V\n0,1,0\n1,1,0\n";
    const auto r = psctl("tune --csv " + csv, true);
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.out.find("at least 10 rows"), std::string::npos) << r.out;
    std::remove(csv.c_str());
}

TEST(PsctlOfflineCli, EepromImageDecodesToTheParameterFile) {
    const std::string params = temp_path("p.txt"), hex = temp_path("ee.hex");
    std::ofstream(params) << "kr = 1.5   # gain\nti = 0.4\nalgo = bilinear-pi\nw = 2\n";
    ASSERT_EQ(psctl("eeprom-image --params " + params + " --out " + hex).status, 0);
    const auto image = read_hex(hex, pscontrol::kEepromSize);
    pscontrol::ParamSet p;
    uint16_t seq = 0;
    ASSERT_EQ(pscontrol::decode_record(image.data() + pscontrol::kSlotAddress[0], p, seq), pscontrol::RecordStatus::ok);
    EXPECT_EQ(seq, 1);
    EXPECT_EQ(p.get(pscontrol::ParamId::kr), 1500);
    EXPECT_EQ(p.get(pscontrol::ParamId::ti), 400);
    EXPECT_EQ(p.get(pscontrol::ParamId::w), 2000);
    EXPECT_EQ(p.get(pscontrol::ParamId::tv), 110);  // not in the file: the default
    pscontrol::ParamSet q;
    EXPECT_EQ(pscontrol::decode_record(image.data() + pscontrol::kSlotAddress[1], q, seq), pscontrol::RecordStatus::blank);
    EXPECT_EQ(image[pscontrol::kEventRingAddress], 0xFF);  // the event ring is not in the image
    // a set the firmware's fixed-point law refuses is not turned into an image
    std::ofstream(params) << "kr = 1\nti = 0.001\n";
    const auto r = psctl("eeprom-image --params " + params + " --out " + hex, true);
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.out.find("the firmware would refuse this set: gain too high for fixed point"), std::string::npos) << r.out;
    std::remove(params.c_str());
    std::remove(hex.c_str());
}
