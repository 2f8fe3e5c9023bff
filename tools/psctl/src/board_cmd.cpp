#include "board_cmd.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>

#include "capture.hpp"
#include "device.hpp"
#include "param_file.hpp"

namespace psctl {

volatile std::sig_atomic_t g_interrupted = 0;
int g_exit_status = 0;

namespace {

using pscontrol::ParamId;

std::unique_ptr<Device> connect(const GlobalOptions& g) {
    if (g.port.empty())
        throw std::invalid_argument("--port is required (e.g. --port /dev/ttyUSB0, or the path given to pssim --pty)");
    return std::make_unique<Device>(g.port, g.timeout);
}

double seconds_param(Device& d, const char* name) {
    const std::string r = d.command(std::string("get ") + name);  // "tv=0.110"
    return std::stod(r.substr(r.find('=') + 1));
}
std::string text_param(Device& d, const char* name) {
    const std::string r = d.command(std::string("get ") + name);
    return r.substr(r.find('=') + 1);
}

// ---- the thin commands ----

void add_thin(CLI::App& app, GlobalOptions& g) {
    auto plain = [&](const char* name, const char* help, const char* line) {
        app.add_subcommand(name, help)->callback([&g, line] {
            std::cout << connect(g)->command(line) << "\n";
        });
    };
    plain("status", "the loop now: mode, setpoint, measurement, output, drops, reset cause", "status");
    plain("save", "store the parameters in the EEPROM (power-cut safe)", "save");
    plain("load", "back to the saved parameters", "load");
    plain("defaults", "the documented default parameters (not saved)", "defaults");

    auto name = std::make_shared<std::string>();
    auto* get = app.add_subcommand("get", "every parameter, or one");
    get->add_option("NAME", *name, "parameter name (docs/protocol.md)");
    get->callback([&g, name] { std::cout << connect(g)->command(name->empty() ? "get" : "get " + *name) << "\n"; });

    auto kv = std::make_shared<std::pair<std::string, std::string>>();
    auto* set = app.add_subcommand("set", "set one parameter (applied at once, not saved)");
    set->add_option("NAME", kv->first, "parameter name")->required();
    set->add_option("VALUE", kv->second, "value, as in the parameter table")->required();
    set->callback([&g, kv] { std::cout << connect(g)->command("set " + kv->first + " " + kv->second) << "\n"; });

    auto mode = std::make_shared<std::string>();
    auto* m = app.add_subcommand("mode", "manual or automatic (bumpless both ways)");
    m->add_option("MODE", *mode, "auto | manual")->required()->check(CLI::IsMember({"auto", "manual"}));
    m->callback([&g, mode] { std::cout << connect(g)->command("mode " + *mode) << "\n"; });

    app.add_subcommand("events", "the event log, oldest first")->callback([&g] {
        auto d = connect(g);
        for (const auto& l : d->events()) std::cout << l << "\n";
    });
}

// ---- params pull / push ----

void params_pull(const GlobalOptions& g, const std::string& file) {
    auto d = connect(g);
    const auto now = d->parameters();
    std::vector<std::pair<ParamId, std::string>> values;
    for (uint8_t i = 0; i < pscontrol::kParamCount; ++i) {
        const auto info = pscontrol::param_info(ParamId(i));
        const auto it = now.find(info.name);
        if (it == now.end()) throw LinkError(g.port + ": `get` did not list " + std::string(info.name));
        values.emplace_back(ParamId(i), it->second);
    }
    std::time_t t = std::time(nullptr);
    char date[32];
    std::strftime(date, sizeof date, "%Y-%m-%d %H:%M", std::localtime(&t));
    const std::string header = "# pscontrol parameters from " + g.port + " (" + d->firmware() + "), " + date +
                               "\n# psctl params push FILE sets them, psctl save stores them. name = value  # unit: meaning\n";
    std::ofstream f(file);
    if (!f) throw std::invalid_argument(file + ": cannot write the parameter file");
    f << format_param_file(values, header);
    std::cout << "pulled " << values.size() << " parameters into " << file << "\n";
}

void params_push(const GlobalOptions& g, const std::string& file, bool save) {
    const auto entries = read_param_file(file);  // the whole file first: nothing is sent if a line is bad
    auto d = connect(g);
    const auto before = d->parameters();
    // the mode last, so that the values a switch to auto starts from are in place
    std::vector<ParamEntry> order;
    for (const auto& e : entries) if (e.id != ParamId::mode) order.push_back(e);
    for (const auto& e : entries) if (e.id == ParamId::mode) order.push_back(e);
    std::vector<const ParamEntry*> done;
    for (const auto& e : order) {
        const std::string name = pscontrol::param_info(e.id).name;
        try {
            d->command("set " + name + " " + e.text);
            done.push_back(&e);
        } catch (const DeviceRefused& r) {
            // put back what this push changed, newest first
            for (auto it = done.rbegin(); it != done.rend(); ++it) {
                const std::string n = pscontrol::param_info((*it)->id).name;
                d->command("set " + n + " " + before.at(n));
            }
            throw DeviceRefused(file + ":" + std::to_string(e.line) + ": " + name + " = " + e.text + ": " + r.what() +
                                " (the " + std::to_string(done.size()) + " values set before it were restored)");
        }
    }
    int differ = 0;
    for (const auto& e : order) {
        const std::string name = pscontrol::param_info(e.id).name;
        const std::string back = text_param(*d, name.c_str());
        if (back != e.text) {
            std::cerr << "psctl: " << file << ":" << e.line << ": " << name << " reads back as " << back << ", not "
                      << e.text << "\n";
            ++differ;
        }
    }
    std::cout << "pushed " << order.size() << " parameters from " << file << ", " << differ << " differ on read-back\n";
    if (differ) g_exit_status = 1;
    if (save && !differ) std::cout << d->command("save") << "\n";
}

// ---- log and step ----

struct Recorder {
    Recorder(Device& dev, double tv_s, double eps_) : d(dev), tv(tv_s), eps(eps_) {}
    Device& d;
    double tv, eps;
    long n0 = -1;
    double prev_m = -1;
    std::vector<CaptureRow> rows;
    bool recording = true;
    void take(const DataLine& l) {
        if (!recording) return;
        if (n0 < 0) n0 = l.n;
        const double u = eps > 0 && prev_m >= 0 ? prev_m : l.m_V;
        prev_m = l.m_V;
        rows.push_back({double(l.n - n0) * tv, l, u});
    }
    double t() const { return rows.empty() ? 0 : rows.back().t_s; }
    // Collects until the capture spans `until` seconds; a silence of `timeout` is an error.
    void until(double t_end, double timeout, const char* what, double progress_total) {
        auto last = std::chrono::steady_clock::now();
        const bool tty = isatty(2);
        while (t() < t_end && !g_interrupted) {
            if (!d.pump(0.25)) {
                if (std::chrono::steady_clock::now() - last > std::chrono::duration<double>(timeout))
                    throw LinkError(d.port() + ": no data lines for " + std::to_string(int(timeout)) + " s");
                continue;
            }
            last = std::chrono::steady_clock::now();
            if (tty && rows.size() % 10 == 0)
                std::fprintf(stderr, "\r%s: %6.1f of %.1f s, %zu lines", what, t(), progress_total, rows.size());
        }
        if (tty) std::fprintf(stderr, "\n");
    }
};

void log_cmd(const GlobalOptions& g, double duration, const std::string& csv, const std::string& plot, int every) {
    auto d = connect(g);
    Recorder rec(*d, seconds_param(*d, "tv") * every, seconds_param(*d, "eps"));
    d->on_data([&rec](const DataLine& l) { rec.take(l); });
    d->command(every == 1 ? "log on" : "log every " + std::to_string(every));
    try {
        rec.until(duration, std::max(3.0, 3 * rec.tv), "log", duration);
    } catch (...) {
        d->command("log off");
        throw;
    }
    rec.recording = false;
    d->command("log off");
    write_capture_csv(csv, rec.rows);
    std::cout << "logged " << rec.rows.size() << " lines, " << rec.t() << " s, into " << csv << "\n";
    if (!plot.empty()) write_capture_plot(plot, csv, "psctl log " + g.port);
    if (g_interrupted) g_exit_status = 130;
}

struct StepOptions {
    double from = 0, to = 0, duration = 0, settle = 2.0, pre = -1;
    std::string csv, plot;
};

void step_cmd(const GlobalOptions& g, const StepOptions& o) {
    auto d = connect(g);
    const double tv = seconds_param(*d, "tv"), eps = seconds_param(*d, "eps");
    const std::string old_mode = text_param(*d, "mode"), old_m = text_param(*d, "m");
    Recorder rec(*d, tv, eps);
    rec.recording = false;
    d->on_data([&rec](const DataLine& l) { rec.take(l); });
    // whatever happens from here (an error, Ctrl-C), the board ends in the mode it had
    auto restore = [&] {
        d->command("log off");
        if (old_mode == "auto") d->command("mode auto");
        else d->command("set m " + old_m);
    };
    try {
        d->command("mode manual");
        char v[32];
        std::snprintf(v, sizeof v, "%.3f", o.from);
        d->command(std::string("set m ") + v);
        d->command("log on");
        rec.recording = true;  // settling at U0: recorded, then dropped
        rec.until(o.settle, 3 + 3 * tv, "settle", o.settle);
        rec.rows.clear();
        rec.n0 = -1;
        const double pre = o.pre >= 0 ? o.pre : std::max(5 * tv, 0.1 * o.duration);
        rec.until(pre, 3 + 3 * tv, "before the step", pre);
        std::snprintf(v, sizeof v, "%.3f", o.to);
        if (!g_interrupted) d->command(std::string("set m ") + v);
        const double t_step = rec.t();
        rec.until(t_step + o.duration, 3 + 3 * tv, "step", t_step + o.duration);
        rec.recording = false;
    } catch (...) {
        restore();
        throw;
    }
    restore();
    write_capture_csv(o.csv, rec.rows);
    std::cout << "step " << o.from << " V -> " << o.to << " V: " << rec.rows.size() << " lines, " << rec.t()
              << " s, into " << o.csv << " (mode " << old_mode << " restored)\n";
    if (!o.plot.empty()) write_capture_plot(o.plot, o.csv, "psctl step " + g.port);
    if (g_interrupted) g_exit_status = 130;
}

// ---- flash: avrdude through the bootloader ----

void flash_cmd(const GlobalOptions& g, const std::string& hex, const std::string& part, const std::string& avrdude) {
    if (g.port.empty()) throw std::invalid_argument("--port is required");
    if (!std::ifstream(hex)) throw std::invalid_argument(hex + ": cannot read the image");
    try {
        Device d(g.port, 1.0);
        d.command("boot");  // "ok boot": the application resets into the bootloader, which listens 8 s
        std::cout << "psctl: " << d.firmware() << " on " << g.port << " entered its bootloader\n";
    } catch (const LinkError& e) {
        std::cout << "psctl: no application answers on " << g.port << " (" << e.what()
                  << "); assuming the bootloader listens\n";
    }
    std::vector<std::string> args = {avrdude, "-c", "arduino", "-p", part, "-P", g.port, "-b", "38400",
                                      "-U", "flash:w:" + hex + ":i"};
    std::cout << "psctl:";
    for (const auto& a : args) std::cout << " " << a;
    std::cout << std::endl;
    const pid_t pid = fork();
    if (pid < 0) throw std::runtime_error("cannot start avrdude");
    if (pid == 0) {
        std::vector<char*> argv;
        for (auto& a : args) argv.push_back(a.data());
        argv.push_back(nullptr);
        execvp(argv[0], argv.data());
        std::perror(("psctl: " + avrdude).c_str());
        _exit(127);
    }
    int status = 0;
    while (waitpid(pid, &status, 0) < 0) {
    }
    const int rc = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    if (rc) std::cerr << "psctl: avrdude failed (exit status " << rc << ")\n";
    g_exit_status = rc;
}

}  // namespace

void add_board_commands(CLI::App& app, GlobalOptions& g) {
    add_thin(app, g);

    auto* params = app.add_subcommand("params", "parameter files: pull from the board, push to it");
    params->require_subcommand(1);
    auto pull_file = std::make_shared<std::string>();
    params->add_subcommand("pull", "write every parameter to FILE (name = value  # unit: meaning)")
        ->callback([&g, pull_file] { params_pull(g, *pull_file); })
        ->add_option("FILE", *pull_file, "parameter file to write")->required();
    auto push = std::make_shared<std::pair<std::string, bool>>();
    auto* cpush = params->add_subcommand("push", "check FILE whole, set every value, read each back");
    cpush->add_option("FILE", push->first, "parameter file")->required();
    cpush->add_flag("--save", push->second, "save on the board afterwards");
    cpush->callback([&g, push] { params_push(g, push->first, push->second); });

    struct LogOpts { double duration = 0; std::string csv, plot; int every = 1; };
    auto lo = std::make_shared<LogOpts>();
    auto* log = app.add_subcommand("log", "capture data lines to CSV (and a PNG)");
    log->add_option("--duration", lo->duration, "seconds of samples (the board's time: n * T_v)")->required()->check(CLI::PositiveNumber);
    log->add_option("--csv", lo->csv, "CSV file: t_s,n,w_V,y_V,m_V,u_V,e_V,mode,sat")->required();
    log->add_option("--plot", lo->plot, "PNG of w, y and u (gnuplot)");
    log->add_option("--every", lo->every, "one line every N samples")->capture_default_str()->check(CLI::Range(1, 10000));
    log->callback([&g, lo] { log_cmd(g, lo->duration, lo->csv, lo->plot, lo->every); });

    auto so = std::make_shared<StepOptions>();
    auto* step = app.add_subcommand("step", "open-loop step in manual mode (identification), mode restored");
    step->add_option("--from", so->from, "output before the step [V]")->required()->check(CLI::Range(0.0, 5.0));
    step->add_option("--to", so->to, "output after the step [V]")->required()->check(CLI::Range(0.0, 5.0));
    step->add_option("--duration", so->duration, "seconds recorded after the step")->required()->check(CLI::PositiveNumber);
    step->add_option("--csv", so->csv, "CSV file (as log; u_V is the step)")->required();
    step->add_option("--settle", so->settle, "seconds at --from before recording")->capture_default_str()->check(CLI::NonNegativeNumber);
    step->add_option("--pre", so->pre, "seconds recorded before the step [max(5 T_v, 10 % of --duration)]")->check(CLI::NonNegativeNumber);
    step->add_option("--plot", so->plot, "PNG of the record");
    step->callback([&g, so] { step_cmd(g, *so); });

    struct FlashOpts { std::string hex, part = "m168", avrdude = "avrdude"; };
    auto fo = std::make_shared<FlashOpts>();
    auto* flash = app.add_subcommand("flash", "upload an application with avrdude through the bootloader");
    flash->add_option("HEX", fo->hex, "Intel HEX image, e.g. build/fw/pscontrol.hex")->required();
    flash->add_option("--part", fo->part, "avrdude part")->capture_default_str();
    flash->add_option("--avrdude", fo->avrdude, "avrdude program")->capture_default_str();
    flash->callback([&g, fo] { flash_cmd(g, fo->hex, fo->part, fo->avrdude); });
}

}  // namespace psctl
