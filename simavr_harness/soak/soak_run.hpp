// pssoak: the application image (build/fw/pscontrol.elf) on the simulated board for hours of simulated
// time under a seeded random stream: setpoint changes, load switching, random valid and invalid commands
// and random bytes, logging on and off, a save every hour and power cuts at random instants (some inside
// a save). After every action the invariants below are checked; the first broken one ends the run.
//   - every command gets its one reply, the one the model predicts (protocol, parameter table, laws);
//   - the parameters change only by a valid command (`get` equals the model);
//   - after each transient in auto (a tuning known to settle, a setpoint step) y is within 1 % of w;
//   - no reset but the power cuts (no watchdog), the sample counter advances (no stuck loop);
//   - the stack keeps >= 64 bytes never touched (the issue-13 margin);
//   - after each cut the saved set is restored (the older or newer one if the cut fell in a save), and
//     the EEPROM's event ring is consistent (soak_ring.hpp) and listed by `events` as it is stored.
#pragma once
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "psapp/eeprom_layout.hpp"
#include "psapp/param_table.hpp"
#include "pssim/board.hpp"
#include "soak_commands.hpp"

namespace pssoak {

struct Options {
    double hours = 24;
    uint32_t seed = 1;
    std::string firmware;
    std::string eeprom_file;  // the run's EEPROM (created blank, removed at the end)
    bool saves_and_cuts = true;  // false: the random streams alone (no saves, no power cuts)
    bool verbose = false;
};

struct Summary {
    double hours = 0;
    double wall_s = 0;
    long valid = 0, invalid = 0, bursts = 0, burst_bytes = 0, log_commands = 0;
    long sets = 0, refused_sets = 0;
    long tracking_checks = 0;
    double worst_tracking_pct = 0;
    long load_switches = 0;
    long saves = 0, cuts = 0, cuts_in_save = 0, restores_checked = 0, ring_checks = 0;
    long events = 0;  // events logged (the ring's seqs)
    int worst_stack_free = 1 << 30;
    long boards = 0;
};

class Failure : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

std::string clock_text(double t_s);  // hh:mm:ss.mmm

class Soak {
public:
    explicit Soak(Options o);
    ~Soak();
    // Runs; throws Failure naming the first broken invariant (what() starts with the simulated time).
    void run();
    Summary summary() const;  // so far
    double now() const;  // simulated seconds since the start, across power cuts

private:
    struct Cut {};  // thrown out of any wait when the scheduled power cut stops the simulation
    void boot();
    void retire_board();
    bool has_saved_match(bool has, const pscontrol::ParamSet& stored, uint16_t seq) const;
    void fail(const std::string& what) const;
    // fails unless the command `line` was answered `want`
    void expect_answer(const std::string& line, const std::string& got, const std::string& want) const;
    void run_to(double t_abs);  // runs the board; throws Cut
    void wait_replies(size_t n, double timeout);
    std::string exec_line(const std::string& line, double timeout = 1.0);
    void exec(const Command& c);
    void check_get();
    void adopt_m();
    void check_status(const std::string& reply);
    void check_events_listing(const std::string& reply);
    void burst();
    void stress_phase();
    void tracking_phase();
    void save();
    void maybe_save();
    void after_cut();
    void schedule_cut();

    Options opt_;
    Rng rng_;
    Summary sum_;
    std::unique_ptr<pssim::Board> board_;
    double t0_ = 0;  // simulated time at this board's power-on
    double wall0_ = 0;
    int resets_ = 0, resets_base_ = 0;
    std::vector<std::string> replies_, events_;
    std::vector<pscontrol::Event> listed_;  // the last `events` listing

    pscontrol::ParamSet model_{};
    bool have_saved_ = false, save_pending_ = false;
    pscontrol::ParamSet saved_{}, pending_{};
    uint16_t saved_seq_ = 0;
    double next_save_ = 3600, next_cut_ = 0, save_started_ = -1;
    double last_status_t_ = -1;
    uint32_t last_n_ = 0;
    uint16_t max_seq_ = 0;
    bool any_event_ = false;
};

}  // namespace pssoak
