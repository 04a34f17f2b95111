# Runtime options for the AddressSanitizer + UndefinedBehaviorSanitizer builds (build-asan/, build-fuzz/). Sourced.
#
# Leak detection is on and needs no suppressions: the whole suite (unit tests, the tools in the e2e tests, test
# discovery at build time) exits without a LeakSanitizer report, so neither PCL nor VTK leaks at exit in what we link
# (checked on Debian 12, PCL 1.13.0, VTK 9.1; LeakSanitizer itself was checked to report a deliberate leak here).
# If a dependency ever does leak, add a suppression file with a comment naming the library and why, rather than
# turning detect_leaks off.
# alloc_dealloc_mismatch=0: PCL 1.13's own PLY reader (pcl::io::loadPolygonFilePLY, used by the mesh round-trip
# test) and its SACSegmentation free with operator delete what was malloc()-ed, inside the distro library; we cannot
# fix that from here, and every other ASan check stays on.
export ASAN_OPTIONS="detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1:alloc_dealloc_mismatch=0"
# Every UBSan report is fatal (the build also uses -fno-sanitize-recover=undefined) and comes with a stack.
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
