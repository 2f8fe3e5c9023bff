#include "pssim/plant_spec.hpp"

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <vector>

#include "psdesign/heater_plant.hpp"
#include "psdesign/linear_plant.hpp"
#include "psdesign/rc_plant.hpp"
#include "pssim/simulator.hpp"

namespace pssim {

namespace {

struct Model {
    const char* kind;
    std::vector<const char*> params;
};
const Model kModels[] = {{"rc", {}}, {"first", {"K", "T"}}, {"fopdt", {"K", "L", "T"}}, {"second", {"K", "wn", "zeta"}}};
const char* const kUsage = "rc, first:K,T, fopdt:K,L,T, second:K,wn,zeta, heater[:K=,L=,T=,amb=,start=]";

std::string num(double v) {
    std::ostringstream o;
    o << v;
    return o.str();
}

// heater[:KEY=VALUE,...]: Bengtsson's heating plant (psdesign/heater_plant.hpp), the paper's numbers
// unless a key says otherwise.
std::unique_ptr<psdesign::Plant> make_heater(const std::string& spec, const std::string& what) {
    psdesign::HeaterModel m;
    const auto colon = spec.find(':');
    bool start_given = false;
    if (colon != std::string::npos) {
        const std::string list = spec.substr(colon + 1);
        if (list.empty() || list.back() == ',') throw InputError(what + "an empty KEY=VALUE");
        std::vector<std::string> seen;
        std::stringstream ss(list);
        for (std::string item; std::getline(ss, item, ',');) {
            const auto eq = item.find('=');
            if (item.empty() || eq == std::string::npos || eq == 0)
                throw InputError(what + "'" + item + "' is not KEY=VALUE (keys: K, L, T, amb, start)");
            const std::string key = item.substr(0, eq), x = item.substr(eq + 1);
            double* field = key == "K"       ? &m.K
                            : key == "L"     ? &m.L
                            : key == "T"     ? &m.T
                            : key == "amb"   ? &m.ambient_C
                            : key == "start" ? &m.start_C
                                             : nullptr;
            if (!field) throw InputError(what + "unknown key '" + key + "' (keys: K, L, T, amb, start)");
            for (const auto& k : seen)
                if (k == key) throw InputError(what + "heater " + key + " given twice");
            seen.push_back(key);
            char* end = nullptr;
            const double v = std::strtod(x.c_str(), &end);
            if (x.empty() || *end) throw InputError(what + "heater " + key + " = '" + x + "' is not a number");
            if (!std::isfinite(v)) throw InputError(what + "heater " + key + " = '" + x + "' is not a finite number");
            *field = v;
            start_given = start_given || key == "start";
        }
    }
    if (!start_given) m.start_C = m.ambient_C;
    auto bad = [&](const char* key, double v, const std::string& rule) {
        throw InputError(what + "heater " + key + " = " + num(v) + ": " + rule);
    };
    if (!(m.K > 0)) bad("K", m.K, "the gain must be positive (sensor volts per pin volt; the paper's is 0.46)");
    if (!(m.L >= 0)) bad("L", m.L, "the dead time must not be negative");
    if (!(m.T > 0)) bad("T", m.T, "the time constant must be positive");
    if (!(m.ambient_C >= 0 && m.ambient_C <= psdesign::HeaterModel::kSensorMaxC))
        bad("amb", m.ambient_C, "the sensor reads 0..50 C (0..5 V)");
    if (!m.can_hold(m.start_C))
        bad("start", m.start_C, "0..5 V on the pin holds only " + num(m.lowest_C()) + " .. " + num(m.highest_C()) +
                                    " C with amb = " + num(m.ambient_C) + ", K = " + num(m.K));
    return std::make_unique<psdesign::HeaterPlant>(m);
}

}  // namespace

std::unique_ptr<psdesign::Plant> make_plant(const std::string& spec) {
    const std::string what = "--plant " + spec + ": ";
    const auto colon = spec.find(':');
    const std::string kind = spec.substr(0, colon);
    if (kind == "heater") return make_heater(spec, what);
    const Model* model = nullptr;
    for (const Model& m : kModels)
        if (kind == m.kind) model = &m;
    if (!model) throw InputError(what + "unknown model '" + kind + "' (" + kUsage + ")");

    std::vector<double> a;
    if (colon != std::string::npos) {
        const std::string list = spec.substr(colon + 1);
        std::stringstream ss(list);
        for (std::string x; std::getline(ss, x, ',');) {
            char* end = nullptr;
            const double v = std::strtod(x.c_str(), &end);
            if (x.empty() || *end) throw InputError(what + "'" + x + "' is not a number");
            if (!std::isfinite(v)) throw InputError(what + "'" + x + "' is not a finite number");
            a.push_back(v);
        }
        if (list.empty() || list.back() == ',') throw InputError(what + "an empty number");
    }
    if (a.size() != model->params.size()) {
        std::string names;
        for (const char* p : model->params) names += std::string(names.empty() ? "" : ",") + p;
        throw InputError(what + kind + (names.empty() ? " takes no numbers" : " takes " + std::to_string(model->params.size()) +
                                                                                " numbers: " + kind + ":" + names));
    }
    auto require = [&](size_t i, bool ok, const char* rule) {
        if (!ok) throw InputError(what + kind + " " + model->params[i] + " = " + num(a[i]) + ": " + rule);
    };
    if (kind == "rc") return std::make_unique<psdesign::RcPlant>();
    require(0, a[0] > 0, "the gain must be positive (the pin drives 0..5 V, the ADC reads 0..5 V)");
    if (kind == "first") {
        require(1, a[1] > 0, "the time constant must be positive");
        return std::make_unique<psdesign::LinearPlant>(psdesign::LinearPlant::first_order(a[0], a[1]));
    }
    if (kind == "fopdt") {
        require(1, a[1] >= 0, "the dead time must not be negative");
        require(2, a[2] > 0, "the time constant must be positive");
        return std::make_unique<psdesign::LinearPlant>(psdesign::LinearPlant::fopdt(a[0], a[1], a[2]));
    }
    require(1, a[1] > 0, "the natural frequency must be positive");
    require(2, a[2] >= 0, "the damping must not be negative");
    return std::make_unique<psdesign::LinearPlant>(psdesign::LinearPlant::second_order(a[0], a[1], a[2]));
}

}  // namespace pssim
