#include "psdesign/heater_plant.hpp"

#include <cmath>
#include <stdexcept>

namespace psdesign {

namespace {
const HeaterModel& checked(const HeaterModel& m) {
    if (!(m.K > 0) || !std::isfinite(m.K)) throw std::invalid_argument("HeaterPlant: K must be positive and finite");
    if (!(m.L >= 0) || !std::isfinite(m.L)) throw std::invalid_argument("HeaterPlant: L must be finite and not negative");
    if (!(m.T > 0) || !std::isfinite(m.T)) throw std::invalid_argument("HeaterPlant: T must be positive and finite");
    if (!std::isfinite(m.ambient_C)) throw std::invalid_argument("HeaterPlant: the ambient must be finite");
    if (!m.can_hold(m.start_C))
        throw std::invalid_argument("HeaterPlant: 0..5 V on the pin cannot hold the start temperature");
    return m;
}
}  // namespace

HeaterPlant::HeaterPlant(const HeaterModel& m)
    : model_(checked(m)), ambient_V_(HeaterModel::volts(m.ambient_C)), lag_(LinearPlant::fopdt(m.K, m.L, m.T)) {
    lag_.hold(m.u_ss(m.start_C));
}

}  // namespace psdesign
