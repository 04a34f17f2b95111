# Runtime options for the AddressSanitizer + UndefinedBehaviorSanitizer builds (build-asan/, build-fuzz/). Sourced.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
