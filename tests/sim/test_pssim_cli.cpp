// The pssim command line: bad input exits 2 with the file/line or name, outputs are written.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>

#include "run_command.hpp"
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace {

using Result = testsupport::CommandResult;

Result pssim(const std::string& args) { return testsupport::run_command(std::string(PSSIM_BIN) + " " + args); }

std::string probe() { return std::string("--firmware ") + PROBE_ELF; }

std::string tmp(const char* tag) { return "/tmp/pssim-cli-" + std::string(tag) + "-" + std::to_string(getpid()); }

}  // namespace

TEST(PssimCli, MissingOrCorruptImageExits2) {
    auto r = pssim("--firmware /nonexistent.elf");
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.out.find("/nonexistent.elf"), std::string::npos);
    const std::string bad = tmp("bad.hex");
    std::ofstream(bad) << ":10000000ZZ\n";
    r = pssim("--firmware " + bad);
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.out.find(bad), std::string::npos);
    std::remove(bad.c_str());
}

TEST(PssimCli, UnknownPresetAndMalformedScenarioExit2) {
    auto r = pssim(probe() + " --scenario fig99");
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.out.find("fig99"), std::string::npos);
    const std::string sc = tmp("sc.txt");
    std::ofstream(sc) << "0.1 uart echo x\n0.2 lod on\n";
    r = pssim(probe() + " --scenario " + sc);
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.out.find(sc + ":2"), std::string::npos) << r.out;
    std::remove(sc.c_str());
}

TEST(PssimCli, UnknownSetNameIsRefusedByTheFirmware) {
    auto r = pssim(probe() + " --set nosuch=1 --duration 0.5");
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.out.find("nosuch"), std::string::npos);
    EXPECT_NE(r.out.find("err unknown parameter"), std::string::npos) << r.out;
    EXPECT_EQ(pssim(probe() + " --set kr=1 --set tv=0.11 --duration 0.3").status, 0);
    EXPECT_EQ(pssim(probe() + " --set kr --duration 0.3").status, 2);
}

TEST(PssimCli, WritesCsvJsonAndPlot) {
    const std::string sc = tmp("run.txt"), csv = tmp("run.csv"), json = tmp("run.json"), png = tmp("run.png");
    std::ofstream(sc) << "0.02 uart pwm 2 614\n0.05 uart set w 3\n2.0 end\n";
    auto r = pssim(probe() + " --scenario " + sc + " --csv " + csv + " --json " + json + " --plot " + png);
    ASSERT_EQ(r.status, 0) << r.out;
    std::ifstream c(csv);
    std::string header;
    std::getline(c, header);
    EXPECT_EQ(header, "t_s,y_V,u_V,adc,load,w_V,m_V");
    int rows = 0;
    for (std::string l; std::getline(c, l);) ++rows;
    EXPECT_NEAR(rows, 2000, 2);  // 1 ms steps for 2 s
    std::ifstream j(json);
    const auto m = nlohmann::json::parse(j);
    ASSERT_EQ(m["steps"].size(), 1u);
    // duty 615/1024 -> 3.003 V: the "step" to w = 3 V settles within 2 % (open loop, but a real RC)
    EXPECT_GT(m["steps"][0]["settling_2pct_s"].get<double>(), 1.5);
    EXPECT_LT(m["steps"][0]["settling_2pct_s"].get<double>(), 2.0);
    EXPECT_GT(m["stack"]["free_bytes"].get<int>(), 64);
    std::ifstream p(png, std::ios::binary);
    char magic[4] = {};
    p.read(magic, 4);
    EXPECT_EQ(std::string(magic + 1, 3), "PNG");
    for (const auto& f : {sc, csv, json, png}) std::remove(f.c_str());
}

TEST(PssimCli, BenchPrintsRates) {
    const auto r = pssim(probe() + " --bench --duration 2");
    ASSERT_EQ(r.status, 0) << r.out;
    EXPECT_NE(r.out.find("simulated s per wall s"), std::string::npos);
    EXPECT_NE(r.out.find("overhead"), std::string::npos);
}
