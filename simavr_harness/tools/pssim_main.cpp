// pssim: run the pscontrol firmware in simavr with the RC plant (or another model) on the PWM pin.
// See docs/simulation.md. Exit status: 0 done, 1 the AVR crashed or --strict stopped the run, 2 bad input
// (nothing run, no file touched), 3 the run completed but the firmware refused a scenario line, 4 --golden-check
// found a difference.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <set>
#include <sstream>
#include <sys/stat.h>
#include <unistd.h>

#include "key_input.hpp"
#include "lcd_outputs.hpp"
#include "pssim/board.hpp"
#include "pssim/golden_trace.hpp"
#include "pssim/plant_spec.hpp"
#include "pssim/runner.hpp"
#include "pssim/scenario.hpp"

namespace {

using pssim::InputError;
using pssim::make_plant;

volatile std::sig_atomic_t g_interrupted = 0;

std::string exe_dir() {
    char buf[4096];
    const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
    if (n <= 0) return ".";
    std::string p(buf, size_t(n));
    return p.substr(0, p.find_last_of('/'));
}

// An input file named on the command line: a readable regular file, or InputError naming the option.
void require_file(const std::string& option, const std::string& path, const char* what) {
    struct stat st;
    if (::stat(path.c_str(), &st) != 0)
        throw InputError(option + " " + path + ": no such " + what + (option == "--firmware" ? " (build it, or give --firmware)" : ""));
    if (S_ISDIR(st.st_mode)) throw InputError(option + " " + path + ": a directory, not " + std::string("a ") + what + " file");
    if (!S_ISREG(st.st_mode)) throw InputError(option + " " + path + ": not a regular file");
    if (::access(path.c_str(), R_OK) != 0) throw InputError(option + " " + path + ": not readable");
}

// CLI11's PositiveNumber and Range let NaN through (every comparison with NaN is false).
CLI::Validator finite_positive() {
    return CLI::Validator(
        [](std::string& s) -> std::string {
            char* end = nullptr;
            const double v = std::strtod(s.c_str(), &end);
            if (s.empty() || *end || !std::isfinite(v) || !(v > 0)) return "'" + s + "' is not a positive number of seconds";
            return "";
        },
        "POSITIVE");
}
CLI::Validator finite_range(double lo, double hi) {
    return CLI::Validator(
        [lo, hi](std::string& s) -> std::string {
            char* end = nullptr;
            const double v = std::strtod(s.c_str(), &end);
            if (s.empty() || *end || !std::isfinite(v) || v < lo || v > hi)
                return "'" + s + "' is not a number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
            return "";
        },
        "NUMBER");
}

// Sends "set NAME VALUE" for each --set and waits for the firmware's answers; err -> InputError.
void apply_settings(pssim::Board& b, const std::vector<std::pair<std::string, std::string>>& sets) {
    if (sets.empty()) return;
    auto replies = std::make_shared<std::vector<std::string>>();
    b.uart().on_line([replies](double, const std::string& line) {
        if (line.rfind("ok", 0) == 0 || line.rfind("err", 0) == 0) replies->push_back(line);
    });
    b.run_until(0.01);  // past the boot banner
    const size_t before = replies->size();
    double t = b.sim().time();
    for (const auto& s : sets) b.uart().send_line("set " + s.first + " " + s.second, t);
    const double deadline = t + 1.0;
    while (replies->size() < before + sets.size() && b.sim().time() < deadline)
        if (!b.sim().run_for(0.005)) break;
    if (replies->size() < before + sets.size())
        throw pssim::InputError("--set: the firmware did not answer (is it the pscontrol firmware?)");
    for (size_t i = 0; i < sets.size(); ++i) {
        const std::string& r = (*replies)[before + i];
        if (r.rfind("err", 0) == 0)
            throw pssim::InputError("--set " + sets[i].first + "=" + sets[i].second + ": the firmware answered '" + r + "'");
    }
}

pssim::Scenario without_settings(pssim::Scenario sc, const std::set<std::string>& names) {
    std::vector<pssim::Event> kept;
    for (const auto& e : sc.events) {
        if (e.kind == pssim::Event::Kind::uart) {
            std::istringstream s(e.text);
            std::string set, name;
            if ((s >> set >> name) && set == "set" && names.count(name)) continue;  // --set overrides it
        }
        kept.push_back(e);
    }
    sc.events = kept;
    return sc;
}

struct Options {
    std::string firmware, bootloader, scenario = "fig12", eeprom, csv, json, vcd, plot, pty, plant = "rc", mcu, fuses;
    std::vector<std::string> sets;
    double duration = 0, speed = 1.0, dt = 0.001;  // duration 0: not given (the scenario's end / until killed)
    double adc_noise = 0;  // LSB
    uint32_t seed = 1;
    bool strict = false, bench = false, verbose = false;
    pssim_cli::LcdOptions lcd;
    std::string lcd_png_at;  // as given, checked by check_lcd_options
    std::string golden, golden_check;  // --golden FILE records, --golden-check FILE replays (docs/testing.md)
};

// The build tree (bin/..): golden headers name images relative to it.
std::string build_dir() { return exe_dir() + "/.."; }
std::string dir_of(const std::string& path) {
    const auto slash = path.find_last_of('/');
    return slash == std::string::npos ? "." : path.substr(0, slash);
}

// What a golden trace's header records: everything that decides the run.
pssim::GoldenHeader golden_header(const Options& o, const std::string& golden_file) {
    pssim::GoldenHeader h;
    h.add("driver", "pssim");
    h.add("firmware", pssim::path_relative_to(o.firmware, build_dir()));
    h.add("bootloader", pssim::path_relative_to(o.bootloader, build_dir()));
    h.add("mcu", pssim::resolve_mcu(o.mcu, o.firmware, o.bootloader));
    h.add("scenario", pssim::is_preset(o.scenario) ? o.scenario : pssim::path_relative_to(o.scenario, dir_of(golden_file), true));
    h.add("plant", o.plant);
    for (const auto& s : o.sets) h.add("set", s);
    char d[32];
    std::snprintf(d, sizeof d, "%g", o.duration);
    h.add("duration", d);
    if (o.adc_noise > 0) h.add("adc-noise", std::to_string(o.adc_noise) + " seed " + std::to_string(o.seed));
    if (!o.fuses.empty()) h.add("fuses", o.fuses);
    return h;
}

// --golden-check FILE: the options from its header; options also given on the command line must say
// the same (compared as the header would record them), or InputError names the first that differs.
std::vector<std::string> apply_golden_header(Options& o, const std::string& file, const CLI::App& app) {
    pssim::GoldenFile g = pssim::read_golden(file);
    const pssim::GoldenHeader& h = g.header;
    if (h.get("driver", "pssim") != "pssim")
        throw InputError(file + ": recorded by " + h.get("driver") + ", not pssim: replay it with " + h.get("driver") +
                         " --golden-check " + file);
    const pssim::GoldenHeader given = golden_header(o, file);
    for (const char* key : {"firmware", "bootloader", "mcu", "scenario", "plant", "set", "duration"}) {
        const std::string opt = std::string("--") + key;
        if (app.count(opt) && given.all(key) != h.all(key))
            throw InputError(opt + " differs from what " + file + " was recorded with ('" +
                             (h.all(key).empty() ? std::string() : h.all(key).front()) + "'); drop it");
    }
    o.firmware = pssim::path_from(h.get("firmware"), build_dir());
    o.bootloader = pssim::path_from(h.get("bootloader"), build_dir());
    o.mcu = h.get("mcu");
    const std::string sc = h.get("scenario", "fig12");
    o.scenario = pssim::is_preset(sc) ? sc : pssim::path_from(sc, dir_of(file));
    o.plant = h.get("plant", "rc");
    o.sets = h.all("set");
    o.duration = std::strtod(h.get("duration", "0").c_str(), nullptr);
    const std::string noise = h.get("adc-noise");
    if (!noise.empty()) {
        o.adc_noise = std::strtod(noise.c_str(), nullptr);
        const auto seed = noise.find("seed ");
        if (seed != std::string::npos) o.seed = uint32_t(std::strtoul(noise.c_str() + seed + 5, nullptr, 10));
    }
    o.fuses = h.get("fuses");
    return g.events;
}

// The same image and the same UART input, but no plant, no ADC feed, no PWM capture, no trace: what
// the harness costs on top of libsimavr.
double run_bare(const Options& o, const pssim::Scenario& sc, uint64_t cycles) {
    const std::string mcu = pssim::resolve_mcu(o.mcu, o.firmware, o.bootloader);
    pssim::Simulator sim(8000000, mcu);
    if (!o.fuses.empty()) sim.set_fuses(pssim::parse_fuses(o.fuses));
    if (!o.firmware.empty()) sim.load_application(o.firmware);
    if (!o.bootloader.empty()) sim.load_bootloader(o.bootloader);
    pssim::Uart uart(sim, 38400);
    sim.power_on();
    const auto t0 = std::chrono::steady_clock::now();
    for (const auto& e : sc.events) {
        if (sim.seconds_to_cycles(e.t) >= cycles) break;
        sim.run_until(e.t);
        if (e.kind == pssim::Event::Kind::uart) uart.send_line(e.text, e.t);
    }
    sim.run_until_cycle(cycles);
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int run(const Options& o, const std::vector<std::string>& recorded) {
    const bool golden = !o.golden.empty() || !o.golden_check.empty();
    if (golden && (!o.pty.empty() || !o.eeprom.empty() || o.bench))
        throw InputError("--golden and --golden-check runs are self-contained: no --pty, --eeprom or --bench");
    pssim::BoardOptions bo{o.firmware, o.bootloader, o.eeprom, o.strict, o.mcu};
    if (!o.fuses.empty()) bo.fuses = pssim::parse_fuses(o.fuses);
    if (!pssim::is_preset(o.scenario)) require_file("--scenario", o.scenario, "scenario");
    pssim::Scenario sc = pssim::is_preset(o.scenario) ? pssim::preset_scenario(o.scenario)
                                                      : pssim::parse_scenario_file(o.scenario);
    auto plant = make_plant(o.plant);  // checked before the board exists, so a bad spec costs nothing
    pssim::check_perturbations(sc, *plant);
    std::vector<std::pair<std::string, std::string>> sets;
    std::set<std::string> names;
    for (const auto& s : o.sets) {
        const auto eq = s.find('=');
        if (eq == std::string::npos || eq == 0 || eq + 1 == s.size())
            throw pssim::InputError("--set " + s + ": expected NAME=VALUE");
        sets.emplace_back(s.substr(0, eq), s.substr(eq + 1));
        names.insert(s.substr(0, eq));
    }
    sc = without_settings(sc, names);
    pssim_cli::check_lcd_options(o.lcd, o.lcd_png_at, o.duration > 0 ? o.duration : o.pty.empty() ? sc.end_time() : 0);

    pssim::Board board(bo);
    board.use_plant(std::move(plant));
    board.set_adc_noise(o.adc_noise, o.seed);
    pssim_cli::LcdOutputs lcd(board, o.lcd);
    std::unique_ptr<pssim::GoldenRecorder> rec;
    if (golden) {
        rec = std::make_unique<pssim::GoldenRecorder>(board, std::vector<std::string>{o.firmware, o.bootloader});
        if (!o.golden_check.empty()) rec->expect(recorded);
    }
    if (o.verbose)
        board.uart().on_line([](double t, const std::string& line) {
            // bytes outside printable ASCII (a bootloader's binary replies, NUL) as \xNN
            std::string shown;
            char esc[5];
            for (unsigned char c : line) {
                if (c >= 0x20 && c < 0x7F) shown += char(c);
                else std::snprintf(esc, sizeof esc, "\\x%02X", c), shown += esc;
            }
            std::fprintf(stderr, "%10.6f  %s\n", t, shown.c_str());
        });
    board.start();

    if (!o.pty.empty()) {
        const std::string name = board.uart().open_pty(o.pty);
        std::printf("pssim: UART0 on %s (linked from %s), real time x%g%s\n", name.c_str(), o.pty.c_str(), o.speed,
                    o.duration > 0 ? "" : ", until killed");
        std::fflush(stdout);
        board.sim().set_realtime(o.speed);
        board.set_recording(!o.csv.empty() || !o.vcd.empty());  // hours of PWM edges otherwise
        std::signal(SIGINT, [](int) { g_interrupted = 1; });
        std::signal(SIGTERM, [](int) { g_interrupted = 1; });
        pssim_cli::KeyInput keys(board);
        while (!g_interrupted && (o.duration <= 0 || board.sim().time() < o.duration)) {
            keys.poll();
            if (!board.sim().run_for(0.01)) break;
        }
        board.save_eeprom();
        lcd.finish();
        if (!o.csv.empty()) pssim::write_csv(o.csv, board.trace(o.dt), board.plant().volts_per_celsius());
        if (!o.vcd.empty()) board.write_vcd(o.vcd, o.dt);
        return board.sim().stopped() ? 1 : 0;
    }

    const auto t0 = std::chrono::steady_clock::now();
    apply_settings(board, sets);
    pssim::RunResult r = pssim::run_scenario(board, sc, o.duration, o.dt);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    board.save_eeprom();
    lcd.finish();
    if (rec) {
        rec->finish();
        if (!o.golden.empty()) {
            pssim::write_golden(o.golden, golden_header(o, o.golden), rec->events());
            std::fprintf(stderr, "pssim: golden trace %s: %zu events\n", o.golden.c_str(), rec->events().size());
        }
    }

    if (!o.csv.empty()) pssim::write_csv(o.csv, board.trace(o.dt), board.plant().volts_per_celsius());
    if (!o.vcd.empty()) board.write_vcd(o.vcd, o.dt);
    if (!o.plot.empty()) pssim::write_plot(o.plot, board.trace(o.dt), "pssim " + o.scenario);
    if (!o.json.empty()) {
        std::ofstream j(o.json);
        if (!j) throw pssim::InputError(o.json + ": cannot write the JSON file");
        j << pssim::metrics_json(r, o.scenario, board) << "\n";
    }
    if (o.bench) {
        // Short runs are noisy: repeat both until each has taken >= 0.5 s of wall time, take medians.
        auto median = [](std::vector<double> v) {
            std::sort(v.begin(), v.end());
            return v[v.size() / 2];
        };
        std::vector<double> walls{wall}, bares;
        for (double total = wall; total < 0.5 || walls.size() < 5;) {
            pssim::Board b2(bo);
            b2.use_plant(make_plant(o.plant));
            b2.set_adc_noise(o.adc_noise, o.seed);
            b2.start();
            const auto s0 = std::chrono::steady_clock::now();
            apply_settings(b2, sets);
            pssim::run_scenario(b2, sc, o.duration, o.dt);
            walls.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - s0).count());
            total += walls.back();
        }
        for (double total = 0; total < 0.5 || bares.size() < 5;) {
            bares.push_back(run_bare(o, sc, board.sim().cycles()));
            total += bares.back();
        }
        const double bare = median(bares);
        const double wall_med = median(walls);
        const double sim_s = r.end_s;
        std::printf("pssim bench (%s, %.2f simulated s, %llu cycles)\n", o.scenario.c_str(), sim_s,
                    (unsigned long long)board.sim().cycles());
        std::printf("  harness (plant, ADC, UART, trace): %8.1f simulated s per wall s (%.1fx real time at 8 MHz)\n",
                    sim_s / wall_med, sim_s / wall_med);
        std::printf("  bare libsimavr, same image+input:  %8.1f simulated s per wall s\n", sim_s / bare);
        std::printf("  harness overhead:                  %8.1f %%   (medians of %zu and %zu runs)\n",
                    (wall_med / bare - 1.0) * 100.0, walls.size(), bares.size());
    } else {
        std::fputs(pssim::metrics_table(r).c_str(), stdout);
        const pssim::StackReport st = board.sim().stack_report();
        if (st.high_water > st.ramend)
            std::printf("stack: SRAM never written by the stack\n");
        else if (st.bss_end == 0)  // a HEX image has no _end: how much is free is unknown
            std::printf("stack: free bytes unknown (a HEX image or no application: no end of .bss); SRAM written "
                        "from 0x%03x to 0x%03x\n", st.high_water, st.ramend);
        else
            std::printf("stack: %d bytes free at the high-water mark (SRAM 0x%03x..0x%03x used)\n", st.free_bytes(),
                        st.high_water, st.ramend);
    }
    for (const auto& f : r.refused)
        std::fprintf(stderr, "pssim: %s: the firmware refused '%s': %s\n", f.where.c_str(), f.command.c_str(), f.reply.c_str());
    if (rec && !o.golden_check.empty()) {  // the trace decides: refusals and stops are in it
        if (const auto m = rec->mismatch()) {
            std::fprintf(stderr, "pssim: golden-check %s", pssim::describe(*m, o.golden_check, board.sim().frequency()).c_str());
            return 4;
        }
        std::fprintf(stderr, "pssim: golden-check %s: %zu events identical\n", o.golden_check.c_str(), recorded.size());
        return 0;
    }
    if (rec) return 0;  // recorded: a refusal or a stop is part of what was recorded
    if (!r.strict_failure.empty()) {
        std::fprintf(stderr, "pssim: --strict: %s\n", r.strict_failure.c_str());
        return 1;
    }
    if (r.avr_stopped) {
        std::fprintf(stderr, "pssim: the AVR stopped at %.6f s: %s\n", board.sim().time(), board.sim().state_name().c_str());
        return 1;
    }
    return r.refused.empty() ? 0 : 3;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"pssim - the pscontrol firmware in simavr with the RC plant"};
    Options o;
    const std::string fw = exe_dir() + "/../fw/";
    o.firmware = fw + "pscontrol.elf";
    std::string firmware_opt, bootloader_opt;
    app.add_option("--firmware", firmware_opt, "application image (ELF or HEX), or 'none' [build/fw/pscontrol.elf]");
    app.add_option("--bootloader", bootloader_opt, "bootloader image (ELF or HEX), e.g. build/fw/psboot.hex; none by default");
    app.add_option("--scenario", o.scenario, "scenario file or preset (fig12, fig13)")->capture_default_str();
    app.add_option("--set", o.sets, "NAME=VALUE firmware parameter set through its command protocol (repeatable)");
    app.add_option("--duration", o.duration, "simulated seconds, run in full even past the scenario's end (default: the scenario's end)")
        ->check(finite_positive());
    app.add_option("--eeprom", o.eeprom, "EEPROM file: loaded at start, saved at power cycles and at the end");
    app.add_option("--csv", o.csv, "trace: t_s,y_V,u_V,adc,load,w_V,m_V every --dt (the heater adds y_C,w_C)");
    app.add_option("--json", o.json, "metrics as one JSON object");
    app.add_option("--vcd", o.vcd, "value change dump for GTKWave");
    app.add_option("--plot", o.plot, "PNG of w, y and u against time (gnuplot)");
    app.add_option("--pty", o.pty, "expose UART0 as a pseudo-terminal linked from PATH, run in real time; keys 1..4 press S1..S4");
    app.add_option("--speed", o.speed, "real-time factor with --pty")->capture_default_str()->check(finite_positive());
    app.add_option("--dt", o.dt, "trace step [s]")->capture_default_str()->check(finite_range(1e-5, 1.0));
    app.add_option("--plant", o.plant,
                   "rc | first:K,T | fopdt:K,L,T | second:K,wn,zeta | heater[:K=0.46,L=9,T=100,amb=25.7,start=amb]\n"
                   "(heater: Bengtsson's heating plant, 0.1 V/C on ADC5, 4.6 C per pin volt, at rest at start C)")
        ->capture_default_str();
    app.add_option("--adc-noise", o.adc_noise,
                   "uniform noise in +-LSB (5 V/1024) on the plant's voltage at each ADC5 conversion [0]")
        ->check(finite_range(0, 1023));
    app.add_option("--seed", o.seed, "the --adc-noise stream (same seed, same run)")->capture_default_str();
    app.add_option("--mcu", o.mcu, "atmega88 | atmega168 | atmega328p [from the ELF; atmega88 for HEX]");
    app.add_option("--fuses", o.fuses, "L,H,E,LOCK hex bytes software reads as fuses [the documented E2,DD,FC,EF]");
    app.add_flag("--strict", o.strict, "fail when the firmware uses Timer1 in a way simavr 1.6 emulates wrongly");
    app.add_flag("-v,--verbose", o.verbose, "print every line the firmware sends, with its simulated time (other bytes as \\xNN)");
    app.add_flag("--bench", o.bench, "print simulated seconds per wall second, harness vs bare libsimavr");
    app.add_flag("--lcd", o.lcd.print, "print the LCD's two lines on every change: t=1.234 |line 0|line 1|");
    app.add_option("--lcd-trace", o.lcd.trace, "write the same time-stamped LCD lines into FILE");
    app.add_option("--lcd-png", o.lcd.png, "PNG of the LCD's final screen (or the one at --lcd-png-at)");
    app.add_option("--lcd-png-at", o.lcd_png_at, "simulated time T [s] of the --lcd-png picture");
    app.add_option("--golden", o.golden, "write a golden trace of the run into FILE (docs/testing.md)");
    app.add_option("--golden-check", o.golden_check,
                   "replay the run FILE's header describes; exit 4 at the first event that differs")
        ->excludes("--golden");
    app.footer("Keys with --pty: typed on the terminal running pssim, 1 2 3 4 press the buttons S1 S2 S3 S4\n"
               "(MENU, MINUS, PLUS, OK) for 0.15 s each. Scenario lines press them too: '2.0 press S2 0.15',\n"
               "'2.0 hold S3 1.2' (docs/simulation.md).\n"
               "A scenario line '20 perturb -5C' (or '-0.5V') steps the plant's output state at once, like\n"
               "Bengtsson's cold spray on the heater; C needs --plant heater.");
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int rc = app.exit(e);
        return rc == 0 ? 0 : 2;
    }
    if (app.count("--fuses") && o.fuses.empty()) {  // an empty --fuses '' must not mean "the defaults"
        std::fprintf(stderr, "pssim: --fuses '': expected four hex bytes L,H,E,LOCK (e.g. E2,DD,FC,EF)\n");
        return 2;
    }
    if (!firmware_opt.empty()) o.firmware = firmware_opt == "none" ? "" : firmware_opt;
    if (!bootloader_opt.empty()) o.bootloader = bootloader_opt == "none" ? "" : bootloader_opt;
    if (!o.lcd_png_at.empty()) o.lcd.png_at = std::strtod(o.lcd_png_at.c_str(), nullptr);  // checked in run()
    try {
        std::vector<std::string> recorded;
        if (!o.golden_check.empty()) {
            require_file("--golden-check", o.golden_check, "golden trace");
            recorded = apply_golden_header(o, o.golden_check, app);
        }
        if (!o.firmware.empty()) require_file("--firmware", o.firmware, "image");
        if (!o.bootloader.empty()) require_file("--bootloader", o.bootloader, "image");
        return run(o, recorded);
    } catch (const pssim::InputError& e) {
        std::fprintf(stderr, "pssim: %s\n", e.what());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "pssim: %s\n", e.what());
        return 1;
    }
}
