// Deliberately links soft-float routines. It is not an image: tests/CMakeLists.txt runs the float
// check (cmake/check-avr-image.cmake) on it and expects the check to fail, so the build's
// integer-only guard is itself tested.
volatile float g_a = 1.5f, g_b = 2.25f;
volatile long g_out;

int main() {
    g_out = long(g_a * g_b + g_a / g_b);
    for (;;) {
    }
}
