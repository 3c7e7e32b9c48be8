// Under ThreadSanitizer, the first race report ends the test binary (so the run writes no result and fails),
// instead of printing a warning after a passing run.
extern "C" const char* __tsan_default_options() { return "halt_on_error=1:second_deadlock_stack=1"; }
