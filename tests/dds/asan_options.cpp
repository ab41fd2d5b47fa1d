// Debian's Fast DDS 2.9.1 frees RTPSReader objects with a sized delete of the wrong size (ASan
// "new-delete-type-mismatch" inside libfastrtps, in ~RTPSReader, on every reader deletion). That
// one check is off in the DDS executables of sanitizer builds, so they test our code and not
// the library's; everything else ASan checks stays on.
#if defined(__SANITIZE_ADDRESS__)
extern "C" const char* __asan_default_options() { return "new_delete_type_mismatch=0"; }
#endif
