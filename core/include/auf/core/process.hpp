#pragma once
/// \file
/// Process-wide settings and measures for the programs (auf, the benchmarks).

namespace auf {

/// Keeps blocks below 256 MB on the heap and the freed heap in the process (glibc mallopt:
/// M_MMAP_THRESHOLD, M_TRIM_THRESHOLD). A GP kernel matrix is n^2 doubles (5.8 MB at 850
/// readings); by default glibc serves such blocks by fresh mmaps and gives freed memory back to
/// the kernel, so every new matrix is page-faulted in again: on this machine kind that was 30 %
/// of a map fit's time (GaussianProcess::WithHyperparameters at 850 readings). The peer's README
/// measured the same for scikit-learn and sets the same two thresholds. Call once at program
/// start; it changes no result. A no-op where the C library is not glibc.
void KeepLargeBuffersOnHeap();

/// The process's peak resident set so far, MB (getrusage); 0 where it cannot be read.
double PeakResidentMegabytes();

}  // namespace auf
