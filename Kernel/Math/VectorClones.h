#pragma once
/// \file VectorClones.h
/// JANSSEN_VECTOR_CLONES before a function compiles it three times on x86-64 with GCC (baseline
/// SSE2, AVX2, AVX-512), and the loader picks the widest the CPU has, so a default build uses the
/// whole vector unit in the loops that pay for it. The project builds with -ffp-contract=off, so
/// the wider versions form no fused multiply-adds and round exactly as the baseline does.
/// Off under AddressSanitizer and ThreadSanitizer (their instrumentation of the clones' resolvers,
/// which the loader runs before the sanitizer is set up, crashes at start) and when
/// the whole build already targets AVX2 or wider.

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__AVX2__) &&                 \
    !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
#define JANSSEN_VECTOR_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define JANSSEN_VECTOR_CLONES
#endif
