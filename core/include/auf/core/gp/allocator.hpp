#pragma once
/// \file
/// The process's allocator settings for the GP's large buffers. A kernel matrix is n^2 doubles
/// (5.8 MB at 850 readings); glibc serves blocks above 128 kB-32 MB by fresh mmaps and gives freed
/// memory back to the kernel, so every new matrix is page-faulted in again. On this machine kind
/// that was 30 % of a map fit's time (GaussianProcess::WithHyperparameters at 850 readings). The
/// peer's README measured the same for scikit-learn and sets the same two thresholds.

namespace auf::gp {

/// Keeps blocks below 256 MB on the heap and the freed heap in the process (glibc mallopt:
/// M_MMAP_THRESHOLD, M_TRIM_THRESHOLD). Call once at program start; it changes no result.
/// A no-op where the C library is not glibc.
void KeepLargeBuffersOnHeap();

}  // namespace auf::gp
