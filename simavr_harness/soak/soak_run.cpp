#include "soak_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "psapp/eeprom_layout.hpp"
#include "soak_ring.hpp"

using namespace pscontrol;

namespace pssoak {
namespace {

constexpr double kLoadOhms = 20000;     // the paper's load: K = 2/3, so w <= 3 V stays reachable
constexpr int kStackMarginBytes = 64;   // issue 13's margin (tests/firmware/firmware_board.hpp)
constexpr double kSettleS = 20;         // the shortest wait after a step (see tracking_phase)
constexpr double kTrackingPct = 1.0;
constexpr double kNoCutWithinS = 10;    // a cut never falls inside the checks after the previous one

double wall_s() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

bool starts(const std::string& s, const char* p) { return s.rfind(p, 0) == 0; }

// A line as text a terminal can show (random bytes escaped)
std::string shown(const std::string& s) {
    std::string o;
    for (unsigned char c : s) {
        if (c >= 0x20 && c < 0x7F) o += char(c);
        else {
            char b[8];
            std::snprintf(b, sizeof b, "\\x%02X", c);
            o += b;
        }
    }
    return o;
}

bool is_law(ParamId id) { return id <= ParamId::tv && id != ParamId::mode; }  // as avr/app/control.cpp
bool same(const ParamSet& a, const ParamSet& b) { return std::memcmp(a.v, b.v, sizeof a.v) == 0; }
ParamSet defaults() {
    ParamSet d;
    default_params(d);
    return d;
}

}  // namespace

std::string clock_text(double t) {
    const long ms = long(std::llround(t * 1000));
    char b[32];
    std::snprintf(b, sizeof b, "%02ld:%02ld:%02ld.%03ld", ms / 3600000, ms / 60000 % 60, ms / 1000 % 60, ms % 1000);
    return b;
}

Soak::Soak(Options o) : opt_(std::move(o)), rng_(opt_.seed) { model_ = defaults(); }

Soak::~Soak() {
    board_.reset();
    std::remove(opt_.eeprom_file.c_str());
}

double Soak::now() const { return t0_ + (board_ ? board_->sim().time() : 0.0); }

void Soak::fail(const std::string& what) const {
    throw Failure("at " + clock_text(now()) + " simulated (seed " + std::to_string(opt_.seed) + "): " + what);
}

void Soak::expect_answer(const std::string& line, const std::string& got, const std::string& want) const {
    if (got != want) fail("'" + shown(line) + "' answered '" + got + "', expected '" + want + "'");
}

void Soak::schedule_cut() {
    if (!opt_.saves_and_cuts) return;
    if (next_cut_ < now() + kNoCutWithinS) next_cut_ = now() + kNoCutWithinS + draw(rng_, 300, 3300);
    board_->eeprom().cut_power_at(board_->sim().seconds_to_cycles(next_cut_ - t0_), rng_());
}

void Soak::boot() {
    board_ = std::make_unique<pssim::Board>(pssim::BoardOptions{opt_.firmware, "", opt_.eeprom_file, false, "atmega88"});
    board_->set_recording(false);  // hours of PWM edges would fill the memory; nothing here replays them
    board_->uart().on_line([this](double, const std::string& l) {
        if (starts(l, "ok") || starts(l, "err")) replies_.push_back(l);
        else if (starts(l, "ev ")) events_.push_back(l);
    });
    board_->sim().on_reset([this] { ++resets_; });
    replies_.clear();
    events_.clear();
    board_->start();
    resets_base_ = resets_;
    ++sum_.boards;
    last_status_t_ = -1;
    schedule_cut();
    wait_replies(1, 0.5);
    if (replies_.empty() || !starts(replies_[0], "ok pscontrol ")) fail("no start-up banner after power-on");
    replies_.clear();
}

void Soak::retire_board() {
    const pssim::StackReport r = board_->sim().stack_report();
    if (r.overflowed) fail("the stack overflowed");
    sum_.worst_stack_free = std::min(sum_.worst_stack_free, r.free_bytes());
    if (r.free_bytes() < kStackMarginBytes)
        fail("only " + std::to_string(r.free_bytes()) + " bytes of stack never touched (margin " +
             std::to_string(kStackMarginBytes) + ")");
    for (const std::string& w : board_->sim().warnings())
        if (w.find("stack") != std::string::npos) fail("simulator: " + w);
    board_->save_eeprom();
    t0_ += board_->sim().time();
    board_.reset();
}

void Soak::run_to(double t_abs) {
    const uint64_t target = board_->sim().seconds_to_cycles(t_abs - t0_);  // cycles: no rounding loop
    while (board_->sim().cycles() < target) {
        const bool running = board_->sim().run_until_cycle(target);
        if (board_->eeprom().was_cut()) throw Cut{};
        if (!running) fail("the AVR stopped (" + board_->sim().state_name() + ")");
    }
    if (resets_ != resets_base_) fail("a reset that was no power cut (watchdog?)");
}

void Soak::wait_replies(size_t n, double timeout) {
    const double end = now() + timeout;
    while (replies_.size() < n && now() < end) run_to(now() + 0.001);
}

std::string Soak::exec_line(const std::string& line, double timeout) {
    if (!replies_.empty()) fail("a reply nobody asked for: '" + replies_[0] + "'");
    events_.clear();
    board_->uart().send_line(line, board_->sim().time());
    wait_replies(1, timeout + 0.0003 * double(line.size()));  // 260 us a byte at 38400 baud
    if (replies_.empty()) fail("no reply to '" + shown(line) + "'");
    const std::string r = replies_.front();
    replies_.erase(replies_.begin());
    if (opt_.verbose) std::printf("%s  %s -> %s\n", clock_text(now()).c_str(), shown(line).c_str(), r.c_str());
    return r;
}

void Soak::adopt_m() {  // the switch to manual copied the present output into m
    const std::string r = exec_line("get m");
    int32_t raw = -1;
    if (!starts(r, "ok m=") || parse_param(ParamId::m, r.c_str() + 5, raw) != ParseResult::ok)
        fail("'get m' after the switch to manual answered '" + r + "'");
    model_.set(ParamId::m, raw);
}

void Soak::check_get() {
    const std::string r = exec_line("get");
    if (r != get_reply(model_)) fail("the parameters changed without a valid command: 'get' answered\n  " + r + "\n  expected\n  " + get_reply(model_));
}

void Soak::check_status(const std::string& r) {
    char mode[16];
    unsigned w, y, m, n, d[5], reset;
    int sat;
    if (std::sscanf(r.c_str(), "ok mode=%15s w=%u y=%u m=%u sat=%d n=%u drop=%u,%u,%u,%u,%u reset=%u", mode, &w, &y, &m,
                    &sat, &n, &d[0], &d[1], &d[2], &d[3], &d[4], &reset) != 12)
        fail("'status' answered '" + r + "'");
    if (value_text(ParamId::mode, model_.get(ParamId::mode)) != mode) fail("'status' says mode=" + std::string(mode));
    if (reset != unsigned(EventKind::reset_power_on)) fail("'status' says reset=" + std::to_string(reset) + " (not power-on)");
    // (w, y, m are the last sample's: up to T_v old, so not compared with the set)
    // no stuck loop: the sample index advances (T_v is at most 10 s)
    const double t = now();
    if (last_status_t_ >= 0 && t - last_status_t_ > 21 && n == last_n_)
        fail("the sample index stood at " + std::to_string(n) + " for " + std::to_string(t - last_status_t_) + " s");
    last_status_t_ = t;
    last_n_ = n;
}

void Soak::check_events_listing(const std::string& r) {
    int count = -1;
    if (std::sscanf(r.c_str(), "ok events=%d", &count) != 1 || count < 0 || count > kEventRingEntries + 8)
        fail("'events' answered '" + r + "'");
    // protocol 3: the lines came before the count, which counts them (one walk)
    if (int(events_.size()) != count) fail("'" + r + "' after " + std::to_string(events_.size()) + " event lines");
    listed_.clear();
    for (const std::string& l : events_) {
        unsigned seq, sample, kind, arg;
        if (std::sscanf(l.c_str(), "ev %u %u %u %u", &seq, &sample, &kind, &arg) != 4 || seq > 0xFFFF || kind == 0 ||
            kind >= unsigned(EventKind::count) || arg > 255)
            fail("event line '" + l + "'");
        Event e{uint16_t(seq), EventKind(kind), uint8_t(arg), sample};
        if (!listed_.empty() && !seq_newer(e.seq, listed_.back().seq)) fail("events listed out of order: " + l);
        listed_.push_back(e);
        // events logged: the seqs' advance (they wrap at 2^16; a blank EEPROM starts at 0)
        if (!any_event_) sum_.events = long(e.seq) + 1;
        else if (seq_newer(e.seq, max_seq_)) sum_.events += uint16_t(e.seq - max_seq_);
        if (!any_event_ || seq_newer(e.seq, max_seq_)) max_seq_ = e.seq;
        any_event_ = true;
    }
    events_.clear();
}

void Soak::exec(const Command& c) {
    switch (c.kind) {
        case Command::set:
        case Command::mode: {
            ParamSet p = model_;
            p.set(c.id, c.raw);
            const int refusal = is_law(c.id) ? law_refusal(p) : 0;
            const std::string r = exec_line(c.line);
            ++sum_.sets;
            if (refusal) {
                if (r != "err " + std::to_string(refusal)) fail("'" + c.line + "' answered '" + r + "', the law refuses it: err " + std::to_string(refusal));
                ++sum_.refused_sets;
                return;
            }
            const std::string want = std::string("ok ") + param_name(c.id) + "=" + value_text(c.id, c.raw);
            expect_answer(c.line, r, want);
            const bool to_manual = model_.get(ParamId::mode) == 1 && p.get(ParamId::mode) == 0;
            model_ = p;
            if (to_manual) adopt_m();
            return;
        }
        case Command::get_all: {
            const std::string r = exec_line(c.line);
            if (r != get_reply(model_)) fail("'get' answered\n  " + r + "\n  expected\n  " + get_reply(model_));
            return;
        }
        case Command::get_one: {
            const std::string r = exec_line(c.line);
            const std::string want = std::string("ok ") + param_name(c.id) + "=" + value_text(c.id, model_.get(c.id));
            expect_answer(c.line, r, want);
            return;
        }
        case Command::status: return check_status(exec_line(c.line));
        case Command::version: {
            const std::string r = exec_line(c.line);
            if (!starts(r, "ok pscontrol ")) fail("'version' answered '" + r + "'");
            return;
        }
        case Command::events: return check_events_listing(exec_line(c.line));
        case Command::log: {
            const std::string r = exec_line(c.line);
            ++sum_.log_commands;
            expect_answer(c.line, r, c.expect_prefix);
            return;
        }
        case Command::defaults: {
            const std::string r = exec_line(c.line);
            expect_answer(c.line, r, "ok defaults");
            model_ = defaults();  // in auto: m is the default's
            return;
        }
        case Command::load: {
            const std::string r = exec_line(c.line);
            if (r == "err 11" && now() - save_started_ < 1.0) return;  // a save is being written
            if (!have_saved_) {
                if (r != "err 12") fail("'load' with no saved record answered '" + r + "'");
                return;
            }
            unsigned slot, seq;
            if (std::sscanf(r.c_str(), "ok loaded slot=%u seq=%u", &slot, &seq) != 2 || seq != saved_seq_)
                fail("'load' answered '" + r + "', the last save was seq " + std::to_string(saved_seq_));
            const bool to_manual = model_.get(ParamId::mode) == 1 && saved_.get(ParamId::mode) == 0;
            model_ = saved_;
            if (to_manual) adopt_m();
            return;
        }
        case Command::invalid: {
            const std::string r = exec_line(c.line);
            expect_answer(c.line, r, c.expect_prefix);
            return;
        }
    }
}

void Soak::burst() {
    const std::string b = random_burst(rng_, 40) + "\n";
    ++sum_.bursts;
    sum_.burst_bytes += long(b.size());
    int lines = 0;  // an upper bound of the replies: the lines that are not blank
    bool blank = true;
    for (char c : b) {
        if (c == '\n' || c == '\r') {
            if (!blank) ++lines;
            blank = true;
        } else if (c != ' ') {
            blank = false;
        }
    }
    if (!replies_.empty()) fail("a reply nobody asked for: '" + replies_[0] + "'");
    board_->uart().send(b, board_->sim().time());
    const double end = now() + 1.0;
    while (board_->uart().pending() && now() < end) run_to(now() + 0.002);
    run_to(now() + 0.15);
    // an empty line ends a fragment whose end was lost (docs/protocol.md); otherwise it is ignored
    board_->uart().send("\n", board_->sim().time());
    // the answers may wait behind a full transmit buffer: until none has come for 50 ms
    run_to(now() + 0.05);
    for (size_t n = ~size_t(0); n != replies_.size();) {
        n = replies_.size();
        run_to(now() + 0.05);
    }
    if (int(replies_.size()) > lines)
        fail("random bytes '" + shown(b) + "' got " + std::to_string(replies_.size()) + " replies for " + std::to_string(lines) + " lines");
    for (const std::string& r : replies_)
        if (!starts(r, "err ")) fail("random bytes '" + shown(b) + "' answered '" + r + "'");
    if (opt_.verbose)
        std::printf("%s  %s -> %zu err replies\n", clock_text(now()).c_str(), shown(b).c_str(), replies_.size());
    replies_.clear();
}

void Soak::maybe_save() {
    if (opt_.saves_and_cuts && now() >= next_save_) {
        save();
        next_save_ += 3600;
    }
}

void Soak::save() {
    // now and then the power fails while the record is being written (it takes ~0.1 s)
    if (chance(rng_, 0.3)) {
        const double at = draw(rng_, 0, 150000) * 1e-6;
        board_->eeprom().cut_power_at(board_->sim().cycles() + board_->sim().seconds_to_cycles(at), rng_());
    }
    for (int attempt = 0;; ++attempt) {
        save_pending_ = true;
        pending_ = model_;
        save_started_ = now();
        const std::string r = exec_line("save", 1.5);
        unsigned slot, seq;
        if (r == "err 11" && attempt < 5) {  // the previous save (or a load's check) still busy
            save_pending_ = false;
            run_to(now() + 0.3);
            continue;
        }
        if (std::sscanf(r.c_str(), "ok saved slot=%u seq=%u", &slot, &seq) != 2 || slot > 1 ||
            (have_saved_ && seq != uint16_t(saved_seq_ + 1)))
            fail("'save' answered '" + r + "' (the last save: seq " + std::to_string(saved_seq_) + ")");
        saved_ = pending_;
        saved_seq_ = uint16_t(seq);
        have_saved_ = true;
        save_pending_ = false;
        ++sum_.saves;
        return;
    }
}

void Soak::after_cut() {
    ++sum_.cuts;
    if (save_pending_) ++sum_.cuts_in_save;
    const pssim::Eeprom& ee = board_->eeprom();
    const std::vector<uint8_t> bytes = ee.contents();
    // the byte the cut tore, or else the one written last (its entry may be half written)
    int allowance = ee.torn_address();
    if (allowance < 0 && !ee.writes().empty()) allowance = ee.writes().back().address;
    const RingCheck ring = check_ring(bytes, allowance);
    ++sum_.ring_checks;
    if (!ring.problem.empty()) fail("the event ring after the power cut: " + ring.problem);
    ParamSet stored;
    uint16_t seq = 0;
    const bool has = newest_record(bytes, stored, seq);
    // nothing lost: the last completed save is the newest record, or the one being written replaced it
    const bool is_saved = has_saved_match(has, stored, seq);
    const bool is_pending = save_pending_ && has && same(stored, pending_);
    if (!is_saved && !is_pending)
        fail(std::string("after the power cut the EEPROM's newest record is ") + (has ? get_reply(stored) : "none") +
             ", the last save was " + (have_saved_ ? get_reply(saved_) : "none"));
    if (is_pending && !is_saved) {
        saved_ = pending_;
        saved_seq_ = seq;
        have_saved_ = true;
    }
    save_pending_ = false;
    retire_board();
    boot();
    model_ = have_saved_ ? saved_ : defaults();
    check_get();  // every saved set is restored
    ++sum_.restores_checked;
    check_status(exec_line("status"));  // reset=1, power-on
    check_events_listing(exec_line("events"));
    // the listing shows the stored ring as it is, and the new events continue its seqs
    for (const Event& e : ring.entries) {
        if (listed_.empty() || !seq_newer(e.seq, uint16_t(listed_.front().seq - 1))) continue;  // overwritten since
        const auto it = std::find_if(listed_.begin(), listed_.end(), [&e](const Event& l) { return l.seq == e.seq; });
        if (it == listed_.end() || it->kind != e.kind || it->arg != e.arg || it->sample != e.sample)
            fail("the stored event seq " + std::to_string(e.seq) + " is not listed as stored");
    }
    if (!ring.entries.empty()) {
        const uint16_t next = uint16_t(ring.entries.back().seq + 1);
        const auto it = std::find_if(listed_.begin(), listed_.end(), [next](const Event& l) { return l.seq == next; });
        if (it == listed_.end() || it->kind != EventKind::reset_power_on)
            fail("after the power cut the seqs do not continue with the power-on at seq " + std::to_string(next));
    }
}

bool Soak::has_saved_match(bool has, const ParamSet& stored, uint16_t seq) const {
    if (!have_saved_) return !has;
    return has && same(stored, saved_) && seq == saved_seq_;
}

void Soak::stress_phase() {
    const int actions = draw(rng_, 5, 30);
    for (int i = 0; i < actions; ++i) {
        maybe_save();
        const int a = draw(rng_, 0, 99);
        if (a < 45) {
            exec(random_valid(rng_));
            ++sum_.valid;
        } else if (a < 65) {
            exec(random_invalid(rng_));
            ++sum_.invalid;
        } else if (a < 80) {
            burst();
        } else if (a < 85) {
            board_->set_load(!board_->load(), kLoadOhms);
            ++sum_.load_switches;
        } else if (a < 88) {
            board_->set_setpoint_voltage(draw(rng_, 0, 5000) * 1e-3);  // the potentiometer (wsrc pot)
        } else {
            run_to(now() + draw(rng_, 100, 5000) * 1e-3);
        }
        run_to(now() + draw(rng_, 0, 50) * 1e-3);
    }
    check_get();
}

void Soak::tracking_phase() {
    maybe_save();
    Command d;
    d.kind = Command::defaults;
    d.line = "defaults";
    exec(d);
    // a tuning known to settle on the RC (K 1 or 2/3, T 0.5 or 1/3 s): PI/PS gains near the paper's
    // Not the bilinear PID (findings of this soak, docs/testing.md): its recursion u(n) = u(n-2) + ...
    // has a pole at z = -1. Without T_D the numerator cancels it, and a 0/5 V-alternating part of the
    // output, once excited, never decays (y ripples by more than 1 %); with T_D (Tustin: infinite gain at
    // the Nyquist frequency) the loop locks into a 0 V / 5 V alternation for eps near 0. The random sets
    // of the stress phase still use it.
    const Algorithm laws[] = {Algorithm::ps, Algorithm::euler_pi, Algorithm::euler_pid, Algorithm::bilinear_pi};
    const int32_t algo = int32_t(laws[draw(rng_, 0, 3)]);
    const bool pid = algo == int32_t(Algorithm::euler_pid);
    const std::pair<ParamId, int32_t> tuning[] = {
        {ParamId::algo, algo},
        {ParamId::kr, draw(rng_, 500, 2000)},
        {ParamId::ti, draw(rng_, 300, 1000)},
        {ParamId::td, pid ? draw(rng_, 0, 20) : 0},
        {ParamId::tv, draw(rng_, 10, 110)},
        {ParamId::eps, draw(rng_, 0, 1000)},
    };
    for (const auto& [id, raw] : tuning) {
        exec(set_command(id, raw, value_text(id, raw)));
        ++sum_.valid;
        if (model_.get(id) != raw) fail("the tuning " + get_reply(model_) + " was refused at " + param_name(id));
    }
    if (chance(rng_, 0.5)) {
        board_->set_load(!board_->load(), kLoadOhms);
        ++sum_.load_switches;
    }
    if (chance(rng_, 0.3)) {
        Command l;
        l.kind = Command::log;
        const int n = draw(rng_, 0, 10);
        l.line = "log every " + std::to_string(n);
        l.expect_prefix = "ok log every=" + std::to_string(n);
        exec(l);
    }
    const int32_t w = draw(rng_, 1000, 3000);
    exec(set_command(ParamId::w, w, value_text(ParamId::w, w)));
    ++sum_.valid;
    check_status(exec_line("status"));
    const uint32_t n0 = last_n_;
    const double t0 = now();
    // the transient: the integral's closed-loop time constant T_I / (K_R K), K = 2/3 with the load, 12 of
    // them for 1 % and the PS's one-sample lag; at least kSettleS
    const double tau = model_.get(ParamId::ti) * 1e-3 / (model_.get(ParamId::kr) * 1e-3 * 2.0 / 3.0);
    run_to(now() + std::max(kSettleS, 12 * tau));
    for (int k = 0; k < 3; ++k) {
        const double y = board_->plant().output(board_->sim().time());
        const double pct = 100.0 * std::abs(y - w * 1e-3) / (w * 1e-3);
        sum_.worst_tracking_pct = std::max(sum_.worst_tracking_pct, pct);
        if (pct > kTrackingPct) {
            char b[160];
            std::snprintf(b, sizeof b, "y = %.4f V is %.2f %% off w = %.3f V %.0f s after the step (load %s)", y, pct,
                          w * 1e-3, now() - t0, board_->load() ? "on" : "off");
            fail(std::string(b) + " with " + get_reply(model_));
        }
        run_to(now() + 0.5);
    }
    ++sum_.tracking_checks;
    check_status(exec_line("status"));
    // no stuck loop: about one sample every T_v (overruns of a few allowed)
    const double expected = (now() - t0) / (model_.get(ParamId::tv) * 1e-3);
    if (double(last_n_ - n0) < 0.9 * expected - 2)
        fail(std::to_string(last_n_ - n0) + " samples in " + std::to_string(now() - t0) + " s at T_v " +
             value_text(ParamId::tv, model_.get(ParamId::tv)) + " s");
}

Summary Soak::summary() const {
    Summary s = sum_;
    s.hours = now() / 3600;
    s.wall_s = wall_s() - wall0_;
    return s;
}

void Soak::run() {
    wall0_ = wall_s();
    std::remove(opt_.eeprom_file.c_str());
    if (opt_.saves_and_cuts) next_cut_ = draw(rng_, 300, 3300);
    next_save_ = draw(rng_, 600, 3000);  // then every hour: a one-hour run saves too
    boot();
    const double end = opt_.hours * 3600;
    while (now() < end) {
        try {
            stress_phase();
            if (now() < end) tracking_phase();
        } catch (const Cut&) {
            after_cut();
        }
    }
    check_get();
    // the final EEPROM: the ring consistent, the last save the newest record
    const pssim::Eeprom& ee = board_->eeprom();
    const RingCheck ring = check_ring(ee.contents(), ee.writes().empty() ? -1 : ee.writes().back().address);
    ++sum_.ring_checks;
    if (!ring.problem.empty()) fail("the event ring at the end: " + ring.problem);
    ParamSet stored;
    uint16_t seq = 0;
    const bool has = newest_record(ee.contents(), stored, seq);
    if (!has_saved_match(has, stored, seq))
        fail("the EEPROM's newest record is " + (has ? "seq " + std::to_string(seq) + " " + get_reply(stored) : std::string("none")) +
             ", the last save was " + (have_saved_ ? "seq " + std::to_string(saved_seq_) + " " + get_reply(saved_) : std::string("none")));
    sum_ = summary();
    retire_board();
}

}  // namespace pssoak
