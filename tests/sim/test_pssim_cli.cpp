// The pssim command line: bad input exits 2 with the file/line or name, outputs are written.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <memory>
#include <nlohmann/json.hpp>

#include "run_command.hpp"
#include <cmath>
#include <random>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace {

using Result = testsupport::CommandResult;

Result pssim(const std::string& args) { return testsupport::run_command(std::string(PSSIM_BIN) + " " + args); }

std::string probe() { return std::string("--firmware ") + PROBE_ELF; }

std::string tmp(const char* tag);

// The probe image with a scenario of its own commands (the default fig12 speaks the application's
// protocol: the probe refuses its lines, exit 3).
std::string probe_scenario() {
    static const std::string sc = [] {
        const std::string f = tmp("probe.txt");
        std::ofstream(f) << "0.02 uart pwm 2 614\n";
        return f;
    }();
    return sc;
}
std::string probe_run() { return probe() + " --scenario " + probe_scenario(); }

std::string tmp(const char* tag) { return "/tmp/pssim-cli-" + std::string(tag) + "-" + std::to_string(getpid()); }

std::string slurp(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// One Intel HEX record with its checksum.
std::string hex_record(uint8_t type, uint16_t address, const std::vector<uint8_t>& data) {
    char buf[16];
    std::string r = ":";
    unsigned sum = unsigned(data.size()) + (address >> 8) + (address & 0xFF) + type;
    std::snprintf(buf, sizeof buf, "%02X%04X%02X", unsigned(data.size()), address, type);
    r += buf;
    for (uint8_t b : data) {
        std::snprintf(buf, sizeof buf, "%02X", b);
        r += buf;
        sum += b;
    }
    std::snprintf(buf, sizeof buf, "%02X", (0x100 - (sum & 0xFF)) & 0xFF);
    return r + buf;
}

// The lines of the application's HEX file (CR LF as avr-objcopy writes them, CR dropped here).
std::vector<std::string> app_hex_lines() {
    std::vector<std::string> lines;
    std::ifstream f(APP_HEX);
    for (std::string l; std::getline(f, l);) {
        if (!l.empty() && l.back() == '\r') l.pop_back();
        lines.push_back(l);
    }
    return lines;
}

void write_lines(const std::string& path, const std::vector<std::string>& lines) {
    std::ofstream f(path);
    for (const auto& l : lines) f << l << "\n";
}

double json_number(const std::string& path, const char* key) {
    std::ifstream j(path);
    return nlohmann::json::parse(j)[key].get<double>();
}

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
    const std::string sc = tmp("set.txt");
    std::ofstream(sc) << "0.02 uart pwm 2 614\n";  // the probe's own command (fig12 is the application's)
    auto r = pssim(probe() + " --scenario " + sc + " --set nosuch=1 --duration 0.5");
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.out.find("nosuch"), std::string::npos);
    EXPECT_NE(r.out.find("err unknown parameter"), std::string::npos) << r.out;
    EXPECT_EQ(pssim(probe() + " --scenario " + sc + " --set kr=1 --set tv=0.11 --duration 0.3").status, 0);
    EXPECT_EQ(pssim(probe() + " --scenario " + sc + " --set kr --duration 0.3").status, 2);
    std::remove(sc.c_str());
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
    const std::string sc = tmp("bench.txt");
    std::ofstream(sc) << "0.02 uart pwm 2 614\n9.5 end\n";  // as simavr_harness/scenarios/bench-probe.txt
    const auto r = pssim(probe() + " --scenario " + sc + " --bench --duration 2");
    std::remove(sc.c_str());
    ASSERT_EQ(r.status, 0) << r.out;
    EXPECT_NE(r.out.find("simulated s per wall s"), std::string::npos);
    EXPECT_NE(r.out.find("overhead"), std::string::npos);
}

// Issue 12 item 11: an ELF for another machine crashed inside libsimavr's ELF reader (exit 139).
TEST(PssimCli, ElfForAnotherMachineIsNotAnAvrImage) {
    const auto r = pssim("--firmware /bin/ls --duration 0.1");
    EXPECT_EQ(r.status, 2) << r.out;
    EXPECT_TRUE(contains(r.out, "/bin/ls: not an AVR image")) << r.out;
    const auto b = pssim("--firmware none --bootloader /bin/ls --duration 0.1");
    EXPECT_EQ(b.status, 2) << b.out;
    EXPECT_TRUE(contains(b.out, "not an AVR image")) << b.out;
}

// Found by tests/fuzz/fuzz_elf: libsimavr's ELF reader trusts the file; these three damaged copies of the
// probe image each crashed it (a division by zero, two NULL dereferences: exit 136/139). The harness
// checks what the reader relies on first and refuses them.
TEST(PssimCli, DamagedAvrElfIsRefusedNotACrash) {
    std::ifstream in(PROBE_ELF, std::ios::binary);
    const std::string elf((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    ASSERT_GT(elf.size(), 52u);
    auto u16 = [&](size_t at) { return unsigned(uint8_t(elf[at])) | unsigned(uint8_t(elf[at + 1])) << 8; };
    auto u32 = [&](size_t at) { return u16(at) | u16(at + 2) << 16; };
    const size_t shoff = u32(0x20), shentsize = u16(0x2E), shnum = u16(0x30), shstr = u16(0x32);
    const size_t strtab = u32(shoff + shstr * shentsize + 16);  // the section names' sh_offset
    size_t symtab = 0, text = 0;
    for (size_t i = 1; i < shnum; ++i) {
        const size_t h = shoff + i * shentsize;
        if (u32(h + 4) == 2) symtab = h;  // SHT_SYMTAB
        if (elf.compare(strtab + u32(h), 6, std::string(".text", 6)) == 0) text = h;  // with its NUL
    }
    ASSERT_TRUE(symtab && text);
    auto damaged = [&](size_t at, uint32_t value, const char* tag) {
        std::string e = elf;
        for (int i = 0; i < 4; ++i) e[at + i] = char(value >> (8 * i));
        const std::string f = tmp(tag);
        std::ofstream(f, std::ios::binary) << e;
        return f;
    };
    for (const std::string& f : {damaged(symtab + 36, 0, "entsize0.elf"),            // sh_entsize 0
                                 damaged(shoff + shentsize + 0, 0xFFFFFF, "name.elf"),  // a name past the table
                                 damaged(text + 4, 8, "nobits.elf")}) {               // .text SHT_NOBITS
        const auto r = pssim("--firmware " + f + " --duration 0.1");
        EXPECT_EQ(r.status, 2) << f << "\n" << r.out;
        EXPECT_TRUE(contains(r.out, "not an AVR image libsimavr can read")) << r.out;
        std::remove(f.c_str());
    }
}

// Found by tests/fuzz/fuzz_elf after 6.6 million inputs: an ELF whose .eeprom section (651 B) is larger than
// the ATmega88's 512 B EEPROM overflowed it inside libsimavr's avr_load_firmware (SIGSEGV).
TEST(PssimCli, ElfWithTooLargeEepromSectionIsRefused) {
    const auto r = pssim("--firmware " PSC_SOURCE_DIR "/tests/fuzz/corpus/fuzz_elf/eeprom-too-large.elf --duration 0.1");
    EXPECT_EQ(r.status, 2) << r.out;
    // (its flash range wraps too: refused by that check, before the .eeprom's)
    EXPECT_TRUE(contains(r.out, ": its .eeprom (651 B) or .fuse (0 B) section is larger than the chip's") ||
                contains(r.out, ": image larger than the 8 KB flash"))
        << r.out;
}

// fuzz_elf (the CI smoke): an ELF whose flash base plus size wrapped past 2^32 passed the size check and
// avr_load_firmware's copy crashed (SIGSEGV)
TEST(PssimCli, ElfWhoseFlashRangeWrapsIsRefused) {
    const auto r = pssim("--firmware " PSC_SOURCE_DIR "/tests/fuzz/corpus/fuzz_elf/flash-base-wraps.elf --duration 0.1");
    EXPECT_EQ(r.status, 2) << r.out;
    EXPECT_TRUE(contains(r.out, "image larger than the 8 KB flash")) << r.out;
}

// Issue 12 item 12: simavr's reader printed "invalid checksum", loaded the lines before it, and the AVR
// crashed (exit 1, with a "1280 bytes free (SRAM 0x500..0x4ff used)" stack line).
TEST(PssimCli, HexWithABadChecksumIsRefusedNamingTheLine) {
    auto lines = app_hex_lines();
    ASSERT_GT(lines.size(), 10u);
    const std::string bad = tmp("badsum.hex");
    std::string& l3 = lines[2];
    const unsigned sum = unsigned(std::stoul(l3.substr(l3.size() - 2), nullptr, 16));
    char fixed[3];
    std::snprintf(fixed, sizeof fixed, "%02X", (sum + 1) & 0xFF);
    l3.replace(l3.size() - 2, 2, fixed);
    write_lines(bad, lines);
    const auto r = pssim("--firmware " + bad + " --duration 0.2");
    EXPECT_EQ(r.status, 2) << r.out;
    EXPECT_TRUE(contains(r.out, bad + ":3: checksum")) << r.out;
    EXPECT_FALSE(contains(r.out, "stack:")) << r.out;  // nothing ran
    std::remove(bad.c_str());
}

TEST(PssimCli, HexRecordsAreValidatedBeforeAnythingRuns) {
    const std::string f = tmp("rec.hex");
    const auto lines = app_hex_lines();
    auto refused = [&](std::vector<std::string> ls, const std::string& expect) {
        write_lines(f, ls);
        const auto r = pssim("--firmware " + f + " --duration 0.2");
        EXPECT_EQ(r.status, 2) << expect << "\n" << r.out;
        EXPECT_TRUE(contains(r.out, expect)) << r.out;
    };
    auto with = [&](size_t at, const std::string& line) {
        auto ls = lines;
        ls.insert(ls.begin() + long(at), line);
        return ls;
    };
    refused(with(1, hex_record(0x07, 0, {1, 2})), f + ":2: unknown record type 0x7");
    refused(with(1, hex_record(0x00, 0x1FFE, {1, 2, 3, 4})), f + ":2: data at 0x1FFE..0x2001 beyond the 8 KB flash");
    refused(with(1, ":0200000012"), f + ":2: byte count 2 does not match");
    refused(with(1, ":10000000ZZ"), f + ":2:");
    refused(with(1, "garbage"), f + ":2: not an Intel HEX record");
    auto no_eof = lines;
    while (!no_eof.empty() && no_eof.back().substr(7, 2) != "01") no_eof.pop_back();
    no_eof.pop_back();
    refused(no_eof, "no end-of-file record");
    // the unchanged file runs
    write_lines(f, lines);
    EXPECT_EQ(pssim("--firmware " + f + " --duration 0.2").status, 0);
    std::remove(f.c_str());
}

// Issue 12 item 14: a --eeprom file of the wrong size was truncated or padded to 512 B at the end.
TEST(PssimCli, EepromFileOfTheWrongSizeIsRefusedAndLeftByteForByte) {
    std::mt19937 rng(12);
    for (size_t size : {size_t(0), size_t(100), size_t(511), size_t(513), size_t(4096)}) {
        const std::string f = tmp("ee.bin");
        std::string bytes(size, '\0');
        for (char& c : bytes) c = char(rng());
        std::ofstream(f, std::ios::binary) << bytes;
        const auto r = pssim(probe_run() + " --eeprom " + f + " --duration 0.2");
        EXPECT_EQ(r.status, 2) << size << "\n" << r.out;
        EXPECT_TRUE(contains(r.out, f + ": " + std::to_string(size) + " bytes")) << r.out;
        EXPECT_TRUE(contains(r.out, "512")) << r.out;
        EXPECT_EQ(slurp(f), bytes) << size;  // not a byte changed
        std::remove(f.c_str());
    }
    const std::string dir = tmp("ee.dir");
    ::mkdir(dir.c_str(), 0700);
    EXPECT_EQ(pssim(probe_run() + " --eeprom " + dir + " --duration 0.2").status, 2);
    ::rmdir(dir.c_str());
    EXPECT_EQ(pssim(probe_run() + " --eeprom /nonexistent-dir/ee.bin --duration 0.2").status, 2);
    // a missing file is still an erased EEPROM, created at the end; the right size is taken as it is
    const std::string fresh = tmp("ee-new.bin");
    std::remove(fresh.c_str());
    ASSERT_EQ(pssim(probe_run() + " --eeprom " + fresh + " --duration 0.2").status, 0);
    EXPECT_EQ(slurp(fresh).size(), 512u);
    EXPECT_EQ(pssim(probe_run() + " --eeprom " + fresh + " --duration 0.2").status, 0);
    std::remove(fresh.c_str());
}

// Issue 12 item 15: --duration -1, 0, nan were ignored.
TEST(PssimCli, DurationMustBeAPositiveNumber) {
    for (const char* d : {"-1", "0", "nan", "inf", "-inf", "1s", ""}) {
        const auto r = pssim(probe() + " --duration '" + d + "'");
        EXPECT_EQ(r.status, 2) << d << "\n" << r.out;
        EXPECT_TRUE(contains(r.out, "--duration")) << r.out;
    }
    EXPECT_EQ(pssim(probe() + " --dt nan --duration 0.1").status, 2);
    EXPECT_EQ(pssim(probe() + " --speed nan --duration 0.1").status, 2);
}

// Issue 12 item 15: --duration longer than the scenario stopped at the scenario's end (fig12 --duration
// 200 ran 9.5 s).
TEST(PssimCli, DurationRunsPastTheScenarioEnd) {
    const std::string sc = tmp("short.txt"), json = tmp("short.json");
    std::ofstream(sc) << "0.02 uart pwm 2 614\n0.5 end\n";
    ASSERT_EQ(pssim(probe() + " --scenario " + sc + " --duration 3 --json " + json).status, 0);
    EXPECT_NEAR(json_number(json, "end_s"), 3.0, 1e-6);
    ASSERT_EQ(pssim(probe() + " --scenario " + sc + " --json " + json).status, 0);
    EXPECT_NEAR(json_number(json, "end_s"), 0.5, 1e-6);  // without --duration: the scenario's end
    ASSERT_EQ(pssim(probe() + " --scenario " + sc + " --duration 0.25 --json " + json).status, 0);
    EXPECT_NEAR(json_number(json, "end_s"), 0.25, 1e-6);  // shorter: cut there
    // the application's fig12 (end at 9.5 s) for 12 s
    ASSERT_EQ(pssim("--scenario fig12 --duration 12 --json " + json).status, 0);
    EXPECT_NEAR(json_number(json, "end_s"), 12.0, 1e-6);
    std::remove(sc.c_str());
    std::remove(json.c_str());
}

// Issue 12 item 15: first:nan,1 ran (nan -> 3.000, ripple -inf mV); fopdt:-1,2,3 was accepted; the
// error for fopdt:1,2,0 named "first_order".
TEST(PssimCli, PlantSpecsAreCheckedInTheUsersWords) {
    auto refused = [](const std::string& spec, const std::string& expect) {
        const auto r = pssim(probe_run() + " --plant " + spec + " --duration 0.1");
        EXPECT_EQ(r.status, 2) << spec << "\n" << r.out;
        EXPECT_TRUE(contains(r.out, "--plant " + spec + ": " + expect)) << r.out;
        EXPECT_FALSE(contains(r.out, "first_order")) << r.out;
    };
    refused("first:nan,1", "'nan' is not a finite number");
    refused("first:1,inf", "'inf' is not a finite number");
    refused("fopdt:-1,2,3", "fopdt K = -1: the gain must be positive");
    refused("fopdt:1,2,0", "fopdt T = 0: the time constant must be positive");
    refused("fopdt:1,-2,3", "fopdt L = -2: the dead time must not be negative");
    refused("second:1,0,0.5", "second wn = 0");
    refused("second:1,2,-1", "second zeta = -1");
    refused("first:1", "first takes 2 numbers: first:K,T");
    refused("first:1,", "an empty number");
    refused("rc:1", "rc takes no numbers");
    refused("third:1,2", "unknown model 'third'");
    EXPECT_EQ(pssim(probe_run() + " --plant fopdt:1,0.05,0.5 --duration 0.1").status, 0);
}

// Issue 12 item 15: a directory as --scenario ran as an empty scenario.
TEST(PssimCli, DirectoryAsScenarioOrImageIsRefused) {
    const std::string dir = tmp("scdir");
    ::mkdir(dir.c_str(), 0700);
    auto r = pssim(probe() + " --scenario " + dir);
    EXPECT_EQ(r.status, 2) << r.out;
    EXPECT_TRUE(contains(r.out, "--scenario " + dir + ": a directory")) << r.out;
    r = pssim("--firmware " + dir);
    EXPECT_EQ(r.status, 2) << r.out;
    EXPECT_TRUE(contains(r.out, "--firmware " + dir + ": a directory")) << r.out;
    ::rmdir(dir.c_str());
}

// Issue 12 item 13: `set w 9` answered `err out of range` still gave a step "0.000 -> 9.000" with a
// -9000 mV steady-state error, exit 0.
TEST(PssimCli, RefusedScenarioLinesAreReportedAndLeftOutOfTheMetrics) {
    const std::string sc = tmp("refused.txt"), json = tmp("refused.json");
    std::ofstream(sc) << "0.02 uart log on\n0.02 uart mode auto\n0.1 uart set w 9\n0.5 uart set w 2.5\n4.0 end\n";
    const auto r = pssim("--scenario " + sc + " --json " + json);
    EXPECT_EQ(r.status, 3) << r.out;
    EXPECT_TRUE(contains(r.out, sc + ":3: the firmware refused 'set w 9': err 2")) << r.out;
    EXPECT_FALSE(contains(r.out, "-> 9.000")) << r.out;
    std::ifstream j(json);
    const auto m = nlohmann::json::parse(j);
    ASSERT_EQ(m["steps"].size(), 1u);
    EXPECT_DOUBLE_EQ(m["steps"][0]["t_s"].get<double>(), 0.5);
    EXPECT_DOUBLE_EQ(m["steps"][0]["to_V"].get<double>(), 2.5);  // as the firmware took it: "ok w=2.500"
    EXPECT_LT(std::fabs(m["steps"][0]["ss_error_mV"].get<double>()), 10.0);
    ASSERT_EQ(m["refused"].size(), 1u);
    EXPECT_EQ(m["refused"][0]["where"], sc + ":3");
    EXPECT_EQ(m["refused"][0]["reply"], "err 2");  // out of range
    // every line accepted: exit 0, nothing listed
    std::ofstream(sc) << "0.02 uart log on\n0.02 uart mode auto\n0.1 uart set w 2\n1.0 end\n";
    const auto ok = pssim("--scenario " + sc + " --json " + json);
    EXPECT_EQ(ok.status, 0) << ok.out;
    std::ifstream j2(json);
    EXPECT_EQ(nlohmann::json::parse(j2)["refused"].size(), 0u);
    std::remove(sc.c_str());
    std::remove(json.c_str());
}

TEST(PssimCli, FusesOptionIsChecked) {
    for (const char* f : {"E2,DD,FC", "E2,DD,FC,EF,00", "E2,DD,FC,1FF", "E2,DD,FC,", "x,y,z,w", ""}) {
        const auto r = pssim(std::string("--firmware none --bootloader ") + BOOT_HEX + " --fuses '" + f + "' --duration 0.1");
        EXPECT_EQ(r.status, 2) << f << "\n" << r.out;
        EXPECT_TRUE(contains(r.out, "--fuses")) << r.out;
    }
}

namespace {
// avrdude -U lfuse:r:-:h ... against psboot in pssim --pty; avrdude's stdout (the four values).
// wait_for: a line pssim -v must have printed before avrdude starts (the application's greeting: it
// runs, and its sync detector sends avrdude's first sync to psboot; a fixed start would have to land in
// psboot's 1 s of listening, which a loaded machine misses); empty: psboot listens without end.
std::string avrdude_fuses(const std::string& part, const std::string& pssim_args, const std::string& wait_for = "") {
    const std::string link = tmp("fuseboard");
    const std::string log = link + ".log";
    const std::string script =
        std::string(PSSIM_BIN) + " " + pssim_args + " --pty " + link + " --duration 60 -v >" + log + " 2>&1 & sim=$!; "
        "for i in $(seq 100); do [ -e " + link + " ] && break; sleep 0.1; done; " +
        (wait_for.empty() ? std::string()
                          : "for i in $(seq 300); do grep -qF '" + wait_for + "' " + log + " && break; sleep 0.1; done; ") +
        // avrdude never gives up on a dead pty (docs/simulation.md): under timeout
        "timeout 40 avrdude -c arduino -p " + part + " -P " + link +
        " -b 38400 -U lfuse:r:-:h -U hfuse:r:-:h -U efuse:r:-:h -U lock:r:-:h 2>/dev/null; rc=$?; "
        "kill $sim; wait $sim; exit $rc";
    std::ofstream(link + ".sh") << script << "\n";
    const auto r = testsupport::run_command("bash " + link + ".sh", false);
    std::remove((link + ".sh").c_str());
    const std::string sim_log = slurp(log);
    std::remove(log.c_str());
    return r.status == 0 ? r.out : "avrdude exit " + std::to_string(r.status) + ": " + r.out + "\npssim:\n" + sim_log;
}
}  // namespace

// Issue 12 item 10: fuse reads through psboot returned flash bytes 0..3 (0x0c 0x03 0x6b 0x94 with the
// application loaded). The documented fuses (docs/bootloader.md), and --fuses, come back now.
TEST(PssimCli, AvrdudeReadsTheDocumentedFusesThroughPsboot) {
    // with the ATmega168's application loaded (the default image is the ATmega88's, which an ATmega168
    // does not run: psboot would answer only in its first second)
    EXPECT_EQ(avrdude_fuses("m168", std::string("--mcu atmega168 --firmware ") + APP_M168_HEX + " --bootloader " + BOOT_M168_HEX,
                            "ok pscontrol 0.3.0 p3 atmega168 ready"),
              "0xe2\n0xdd\n0xfc\n0xef\n");
    EXPECT_EQ(avrdude_fuses("m88", std::string("--firmware none --mcu atmega88 --bootloader ") + BOOT_M88_HEX +
                                       " --fuses 62,DF,F9,3F"),
              "0x62\n0xdf\n0xf9\n0x3f\n");
}

// Issue 12 item 12's run printed "1280 bytes free (SRAM 0x500..0x4ff used)" for an AVR that stopped
// before using any stack: a HEX image has no _end, and an untouched paint is no high-water mark.
TEST(PssimCli, StackLineOfAHexImageSaysWhatIsKnown) {
    const std::string f = tmp("cli-sleep.hex");
    write_lines(f, {hex_record(0x00, 0, {0xF8, 0x94, 0x88, 0x95}), ":00000001FF"});  // cli; sleep
    auto r = pssim("--firmware " + f + " --scenario " + probe_scenario() + " --duration 0.1");
    EXPECT_EQ(r.status, 1) << r.out;  // cli; sleep stops simavr
    EXPECT_TRUE(contains(r.out, "stack: SRAM never written by the stack")) << r.out;
    r = pssim(std::string("--firmware ") + APP_HEX + " --duration 0.5");
    EXPECT_EQ(r.status, 0) << r.out;
    EXPECT_TRUE(contains(r.out, "free bytes unknown")) << r.out;
    std::remove(f.c_str());
}
