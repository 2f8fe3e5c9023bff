// The firmware's line protocol (docs/protocol.md) on a serial port: one command, one `ok`/`err` reply;
// data lines that arrive meanwhile go to a sink instead of being mistaken for replies.
#pragma once
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "reply_decode.hpp"
#include "serial_port.hpp"

namespace psctl {

// The device answered `err <reason>`: exit status 1 with the reason.
class DeviceRefused : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct DataLine {  // "n:1234,w:3000,y:2998,m:3008,e:2,mode:1,sat:0", values in mV
    long n = 0;
    double w_V = 0, y_V = 0, m_V = 0, e_V = 0;
    int mode = 0, sat = 0;
};
bool parse_data_line(const std::string& line, DataLine& d);

class Device {
public:
    // Opens the port and checks that a pscontrol firmware answers (`version`) with the protocol this psctl
    // knows (any protocol: only that it is pscontrol, for `flash`); LinkError otherwise.
    explicit Device(const std::string& port, double timeout_s = 2.0, bool any_protocol = false);

    // Sends the command; returns the text after "ok " (DeviceRefused with the error's name on err).
    // event_lines: where the `ev ...` lines before the reply go (`events`), else they are dropped
    std::string command(const std::string& line, std::vector<std::string>* event_lines = nullptr);
    // `events`: the reply's event lines, with the names ("ev seq=12 n=345 saved slot=0").
    std::vector<std::string> events();
    // Every parameter as the firmware prints it (`get`): name -> text.
    std::map<std::string, std::string> parameters();

    // Where data lines go (also while waiting for a reply).
    void on_data(std::function<void(const DataLine&)> sink) { sink_ = std::move(sink); }
    // Waits up to timeout_s for lines, feeding data lines to the sink; false if none came.
    bool pump(double timeout_s);
    // From now on Ctrl-C no longer cuts the waits short: the commands that put the board back (log off,
    // the mode) run, each still bounded by the timeout.
    void restoring() { port_.interruptible(false); }
    const std::string& port() const { return port_.path(); }
    const std::string& firmware() const { return firmware_; }  // "pscontrol 0.3.0 p3 atmega88"
    const FirmwareId& id() const { return id_; }

private:
    std::string reply_line(const std::string& what, std::vector<std::string>* event_lines = nullptr);
    void resync();              // before a command, when an earlier one's reply never came
    bool reply_owed_ = false;
    SerialPort port_;
    double timeout_s_;
    std::function<void(const DataLine&)> sink_;
    std::string firmware_;
    FirmwareId id_;
};

}  // namespace psctl
