#include "pssim/plant_spec.hpp"

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <vector>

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
const char* const kUsage = "rc, first:K,T, fopdt:K,L,T, second:K,wn,zeta";

std::string num(double v) {
    std::ostringstream o;
    o << v;
    return o.str();
}

}  // namespace

std::unique_ptr<psdesign::Plant> make_plant(const std::string& spec) {
    const std::string what = "--plant " + spec + ": ";
    const auto colon = spec.find(':');
    const std::string kind = spec.substr(0, colon);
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
