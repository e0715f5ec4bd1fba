#pragma once

// The two library crashes of docs/fuzzing.md as files: written by bauvox's own writers (the
// bauvox binary, `import --trusted`), then damaged at one field. Nothing binary is committed.

#include <filesystem>

namespace bauvox::test {

/// An HDF5 volume whose fourth attribute message ("local_to_building") has version 0: libhdf5
/// 1.10.8 fails to decode it while building its attribute table and then frees the table's
/// never-written slots (H5A__attr_release_table -> H5A__close, the HDFGroup/hdf5#2649 class).
/// What those slots hold decides whether it crashes; withPerturbedHeap() makes that certain.
std::filesystem::path damagedHdf5(const std::filesystem::path& folder);

/// An OpenVDB volume whose "source_file" metadata string claims 4 GiB (0xFFFFFFF0 bytes):
/// OpenVDB 10 allocates what the file says. Never read it without a memory limit (in-process it
/// grows to tens of GiB before failing).
std::filesystem::path damagedVdb(const std::filesystem::path& folder);

/// Sets MALLOC_PERTURB_ for the processes this one starts from now on (bauvox, its reader
/// process): glibc then fills fresh heap memory with a pattern, as AddressSanitizer's heap did
/// for the fuzzer, so libhdf5's read of never-written memory crashes every time.
void withPerturbedHeap();

}  // namespace bauvox::test
