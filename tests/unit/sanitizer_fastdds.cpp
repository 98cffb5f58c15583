// For test executables that run Fast DDS in-process under ASan (fdi-service-tests): the same two
// exceptions the DDS end-to-end tests make for their processes (tests/integration/lib.sh).
// Fast DDS 2.9.1 itself deletes an RTPSReader through the wrong type (new-delete-type-mismatch
// inside libfastrtps, seen in DataReaderImpl::~DataReaderImpl), and keeps singletons for the
// life of the process. Both are libfastrtps's, not ours: our own allocations are still checked.
// ASAN_OPTIONS / LSAN_OPTIONS from the environment still override these defaults flag by flag.
extern "C" const char* __asan_default_options();
extern "C" const char* __lsan_default_suppressions();

extern "C" const char* __asan_default_options() { return "new_delete_type_mismatch=0"; }
extern "C" const char* __lsan_default_suppressions() {
  return "leak:libfastrtps.so\nleak:libfastcdr.so\nleak:libfoonathan_memory\n";
}
