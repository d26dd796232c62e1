// Linked into every test executable and the processes of a -DCFSNAV_SANITIZE=thread tree
// (cmake/CfsnavTargets.cmake), so a TSan run needs no TSAN_OPTIONS to be right, by hand or in CI.
//
// Cyclone DDS (Debian's libddsc, not instrumented) frees its transmit buffers and address sets
// from its "gc" thread once every other DDS thread has moved past them, a hand-off it makes with
// atomics that TSan cannot see in an uninstrumented library; TSan then reports the free against
// an earlier sendmsg() on the "tev" thread as a race (seen in CI, ingest_test, once in several
// runs). called_from_lib ignores only the memory accesses of the interceptors that libddsc itself
// calls (free, sendmsg, ...): every access in our code, our callbacks on DDS threads included, and
// every mutex stays checked.
extern "C" const char* __tsan_default_suppressions() { return "called_from_lib:libddsc.so\n"; }
