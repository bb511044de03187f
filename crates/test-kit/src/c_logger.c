/* The FMI 2.0 logger (fmi2CallbackLogger) of every test master: the C-ABI suite
 * (tests/fmi_misuse.rs), the call-sequence harness (crates/test-kit/src/fmi_calls.rs, with the fuzz
 * targets and examples/fuzz_cost.rs) and the valgrind driver (scripts/valgrind_driver.c).
 *
 * fmi2CallbackLogger is a C variadic function, which stable Rust cannot define; so it is C, and
 * it formats the message with vsnprintf exactly as a master does: a message that reached it as
 * a format string would be mangled (or crash on %n), so the tests see what a master would show.
 * The Rust tests build this file with `cc -shared -fPIC -O1` and dlopen it
 * (crates/test-kit/src/c_logger.rs); the valgrind driver #includes it.
 *
 * componentEnvironment points at a struct whose first member is an animalopter_logger_sink_t;
 * the logger hands it the formatted text (a NULL format becomes "(null)", messages are cut at
 * 16383 bytes). With a NULL componentEnvironment the message is dropped. */
#include <stdarg.h>
#include <stdio.h>

typedef void (*animalopter_logger_sink_t)(void *env, const char *instance, int status,
                                          const char *category, const char *message);

void animalopter_test_logger(void *env, const char *instance, int status, const char *category,
                             const char *message, ...) {
    char text[16384];
    va_list args;
    va_start(args, message);
    vsnprintf(text, sizeof text, message ? message : "(null)", args);
    va_end(args);
    if (env) (*(animalopter_logger_sink_t *)env)(env, instance, status, category, text);
}
