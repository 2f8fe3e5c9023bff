// pssoak: hours of simulated operation of the application image under a seeded random stream, with its
// invariants checked all along (simavr_harness/soak/soak_run.hpp, docs/testing.md).
//   pssoak --hours 24 --seed 7            the soak (./run soak)
//   pssoak --hours 1 --no-cuts            the random streams alone: no saves, no power cuts
// Exit status 0: every invariant held (the summary says what ran); 1: the first broken one, with its
// simulated time and the seed; 2: bad usage.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <unistd.h>

#include "soak_run.hpp"

namespace {

void print_summary(const pssoak::Summary& s, uint32_t seed) {
    std::printf("pssoak: seed %u, %.2f simulated hours in %.0f s (%.0fx real time), %ld boards\n", seed, s.hours, s.wall_s,
                s.wall_s > 0 ? s.hours * 3600 / s.wall_s : 0.0, s.boards);
    std::printf("  commands       %ld valid (%ld sets, %ld refused by the law as predicted, %ld log), %ld invalid\n",
                s.valid, s.sets, s.refused_sets, s.log_commands, s.invalid);
    std::printf("  random bytes   %ld bursts, %ld bytes\n", s.bursts, s.burst_bytes);
    std::printf("  tracking       %ld setpoint steps settled, worst |y - w| %.2f %% of w; %ld load switches\n",
                s.tracking_checks, s.worst_tracking_pct, s.load_switches);
    std::printf("  saves          %ld; power cuts %ld (%ld inside a save), sets restored %ld\n", s.saves, s.cuts,
                s.cuts_in_save, s.restores_checked);
    std::printf("  events         %ld logged, ring checked %ld times, every listing as long as its count\n", s.events,
                s.ring_checks);
    if (s.worst_stack_free < (1 << 30)) std::printf("  worst stack    %d bytes never touched\n", s.worst_stack_free);
}

}  // namespace

int main(int argc, char** argv) {
    std::setvbuf(stdout, nullptr, _IOLBF, 0);  // progress lines (-v) as they come
    CLI::App app{"pssoak: the firmware for hours of simulated time under random input, invariants checked"};
    pssoak::Options o;
    o.firmware = PSSOAK_DEFAULT_FIRMWARE;
    bool no_cuts = false;
    app.add_option("--hours", o.hours, "simulated hours (default 24)")->check(CLI::Range(0.01, 1000.0));
    app.add_option("--seed", o.seed, "the random stream (default 1)");
    app.add_option("--firmware", o.firmware, "the application image")->check(CLI::ExistingFile);
    app.add_flag("--no-cuts", no_cuts, "the random streams alone: no saves, no power cuts");
    app.add_flag("-v,--verbose", o.verbose, "print every command and its reply");
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        app.exit(e);
        return 2;
    }
    o.saves_and_cuts = !no_cuts;
    o.eeprom_file = "/tmp/pssoak-" + std::to_string(getpid()) + ".eeprom";
    pssoak::Soak soak(o);
    try {
        soak.run();
    } catch (const pssoak::Failure& f) {
        print_summary(soak.summary(), o.seed);
        std::fprintf(stderr, "pssoak: FAILED %s\n", f.what());
        return 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "pssoak: %s\n", e.what());
        return 2;
    }
    print_summary(soak.summary(), o.seed);
    std::printf("pssoak: every invariant held\n");
    return 0;
}
