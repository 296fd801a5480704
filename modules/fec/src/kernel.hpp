#pragma once
// The Gaussian kernel of subtractive clustering, four points at a time.
//
// std::exp is a library call the compiler cannot vectorise without -ffast-math (which would
// break the infinities that make radius 0 exact), and the kernel is most of a mapping run.
// This exp is written with GCC/Clang vector extensions so it compiles to SIMD on any x86-64
// (SSE2 pairs, or AVX registers where enabled) and gives the same bits whatever the ISA:
// the library is built with -ffp-contract=off, so no fused multiply-add changes rounding.
// Accuracy: within 2 ulp of exp on [-708, 0]; exactly 1 at 0; exactly 0 below -708 (where
// exp is below 3e-308, far under the round-off of any potential, which is at least 1).

#include <cstdint>
#include <cstring>

namespace fm::fec::detail {

using Double4 = double __attribute__((vector_size(32)));
using Int4 = std::int64_t __attribute__((vector_size(32)));
using UInt4 = std::uint64_t __attribute__((vector_size(32)));

#define FACEMAP_ALWAYS_INLINE inline __attribute__((always_inline))
// The hot loops are compiled twice, for AVX2 and for baseline x86-64, and picked at run time;
// with contraction off both give the same bits.
#define FACEMAP_HOT __attribute__((target_clones("avx2", "default")))

FACEMAP_ALWAYS_INLINE Double4 load4(const double* p) noexcept {
    Double4 v;
    std::memcpy(&v, p, sizeof v);
    return v;
}

FACEMAP_ALWAYS_INLINE void store4(double* p, Double4 v) noexcept {
    std::memcpy(p, &v, sizeof v);
}

FACEMAP_ALWAYS_INLINE Double4 broadcast4(double x) noexcept {
    return Double4{x, x, x, x};
}

// exp(x) for x <= 0 (x = -inf gives 0).
FACEMAP_ALWAYS_INLINE Double4 expNonPositive4(Double4 x) noexcept {
    constexpr double kLog2e = 1.4426950408889634074;
    constexpr double kLn2Hi = 0x1.62e42fee00000p-1;  // trailing zeros: n * kLn2Hi is exact
    constexpr double kLn2Lo = 0x1.a39ef35793c76p-33;
    constexpr double kShifter = 0x1.8p52;  // adding it rounds to an integer in the low bits
    const Double4 floor = broadcast4(-708.0);
    const Int4 underflow = x < floor;
    const Double4 xs = underflow ? floor : x;  // keeps the arithmetic finite; selected away
    const Double4 shifted = xs * kLog2e + kShifter;
    const Double4 n = shifted - kShifter;
    const Double4 r = (xs - n * kLn2Hi) - n * kLn2Lo;  // |r| <= ln2 / 2 + tiny
    // Taylor series of e^r to degree 13: truncation below 5e-18 relative on |r| <= 0.35.
    Double4 p = broadcast4(1.0 / 6227020800.0);
    p = p * r + 1.0 / 479001600.0;
    p = p * r + 1.0 / 39916800.0;
    p = p * r + 1.0 / 3628800.0;
    p = p * r + 1.0 / 362880.0;
    p = p * r + 1.0 / 40320.0;
    p = p * r + 1.0 / 5040.0;
    p = p * r + 1.0 / 720.0;
    p = p * r + 1.0 / 120.0;
    p = p * r + 1.0 / 24.0;
    p = p * r + 1.0 / 6.0;
    p = p * r + 0.5;
    p = p * r + 1.0;
    p = p * r + 1.0;
    UInt4 bits;
    std::memcpy(&bits, &shifted, sizeof bits);
    const UInt4 scaleBits = (bits + 1023) << 52;  // 2^n; n >= -1022 here, so always normal
    Double4 scale;
    std::memcpy(&scale, &scaleBits, sizeof scale);
    const Double4 result = p * scale;
    return underflow ? broadcast4(0.0) : result;
}

// |x| by clearing the sign bit.
FACEMAP_ALWAYS_INLINE Double4 absolute4(Double4 x) noexcept {
    UInt4 bits;
    std::memcpy(&bits, &x, sizeof bits);
    bits &= 0x7fffffffffffffffULL;
    Double4 out;
    std::memcpy(&out, &bits, sizeof out);
    return out;
}

FACEMAP_ALWAYS_INLINE double horizontalSum(Double4 v) noexcept {
    return (v[0] + v[1]) + (v[2] + v[3]);
}

inline double expNonPositive(double x) noexcept {
    const Double4 v = expNonPositive4(broadcast4(x));
    return v[0];
}

}  // namespace fm::fec::detail
