// Explicit instantiations: one copy of each controller in the library, so the firmware and the bench
// image link the same code and avr-nm can report each update()'s size.
#include "pscontrol/controller.hpp"

namespace pscontrol {

template class Controller<PsLaw>;
template class Controller<EulerLaw<false>>;
template class Controller<EulerLaw<true>>;
template class Controller<RecursiveLaw<false>>;
template class Controller<RecursiveLaw<true>>;

}  // namespace pscontrol
