// Linked with the whole application by the target vector_canary, which must fail to link: a handler for
// an interrupt beyond the application's vector table (bootloader/app_startup.S ends it at the ADC's
// vector) would never run, so app_startup.S defines those vectors itself and the linker refuses a second
// definition (test unused_vector_handler_is_refused, tests/firmware/CMakeLists.txt).
#include <avr/interrupt.h>

ISR(EE_READY_vect) {}
