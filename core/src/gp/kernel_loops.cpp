#include "gp/kernel_loops.hpp"

#include <Eigen/Core>

// Eigen is used here only on blocks of 8 doubles: fixed-size Maps of the callers' arrays (loaded
// and stored unaligned) and fixed-size temporaries on this file's own stack. Nothing crosses
// the interface but pointers, so the wider alignment Eigen assumes under AVX never meets an
// object of the baseline build (see kernel_loops.hpp).
//
// Every element goes through the same vectorised exp, in blocks counted from the array's start,
// the last one zero-padded: the result does not depend on where the array lies in memory.
// (Eigen's loop over a whole Map would take scalar steps up to the first 64-byte boundary and
// sum in an order set by it; with malloc's 16-byte alignment the same fit then differed in its
// last bits from one run to the next.)

namespace auf::gp::detail {

namespace {
constexpr std::ptrdiff_t kBlock = 8;
using Block = Eigen::Array<double, kBlock, 1>;
using ConstBlockMap = Eigen::Map<const Block>;
using BlockMap = Eigen::Map<Block>;

// The last, partial block of an array: its len - from values from `from`, then `pad`.
Block Tail(const double* v, std::ptrdiff_t from, std::ptrdiff_t len, double pad) {
  Block b = Block::Constant(pad);
  for (std::ptrdiff_t k = from; k < len; ++k) b(k - from) = v[k];
  return b;
}
void StoreTail(const Block& b, std::ptrdiff_t from, std::ptrdiff_t len, double* out) {
  for (std::ptrdiff_t k = from; k < len; ++k) out[k] = b(k - from);
}
}  // namespace

void SeKernelFromSquares(const double* d2, std::ptrdiff_t len, double sf2, double c, double s, double* k, double* a) {
  std::ptrdiff_t i = 0;
  for (; i + kBlock <= len; i += kBlock) {
    const Block squares = ConstBlockMap(d2 + i);
    const Block kernel = sf2 * (-c * squares).exp();
    BlockMap(k + i) = kernel;
    if (a) BlockMap(a + i) = kernel * squares * s;
  }
  if (i < len) {
    const Block squares = Tail(d2, i, len, 0.0);
    const Block kernel = sf2 * (-c * squares).exp();
    StoreTail(kernel, i, len, k);
    if (a) StoreTail(kernel * squares * s, i, len, a);
  }
}

void SeKernelToPoint(const double* x, const double* y, std::ptrdiff_t len, double px, double py, double scale, double c,
                     double* out) {
  std::ptrdiff_t i = 0;
  for (; i + kBlock <= len; i += kBlock) {
    BlockMap(out + i) =
        scale * (-c * ((ConstBlockMap(x + i) - px).square() + (ConstBlockMap(y + i) - py).square())).exp();
  }
  if (i < len) {
    const Block xs = Tail(x, i, len, px), ys = Tail(y, i, len, py);
    StoreTail(scale * (-c * ((xs - px).square() + (ys - py).square())).exp(), i, len, out);
  }
}

void SeKernel1d(const double* v, std::ptrdiff_t len, double p, double scale, double c, double* out) {
  std::ptrdiff_t i = 0;
  for (; i + kBlock <= len; i += kBlock) BlockMap(out + i) = scale * (-c * (ConstBlockMap(v + i) - p).square()).exp();
  if (i < len) StoreTail(scale * (-c * (Tail(v, i, len, p) - p).square()).exp(), i, len, out);
}

double Dot(const double* a, const double* b, std::ptrdiff_t len) {
  Block sum = Block::Zero();
  std::ptrdiff_t i = 0;
  for (; i + kBlock <= len; i += kBlock) sum += ConstBlockMap(a + i) * ConstBlockMap(b + i);
  double total = sum.sum();
  for (; i < len; ++i) total += a[i] * b[i];
  return total;
}

void Multiply(const double* a, const double* b, std::ptrdiff_t len, double* out) {
  std::ptrdiff_t i = 0;
  for (; i + kBlock <= len; i += kBlock) BlockMap(out + i) = ConstBlockMap(a + i) * ConstBlockMap(b + i);
  for (; i < len; ++i) out[i] = a[i] * b[i];
}

}  // namespace auf::gp::detail
