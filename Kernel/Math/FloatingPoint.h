#pragma once
/// \file FloatingPoint.h
/// Subnormal numbers off: a bed at rest damps its relative velocities exponentially, so after a
/// while they pass through the subnormal range (below 2.2e-308), where every multiplication costs
/// tens of times more on x86. Flushing them to zero changes no physical result (they are 300 orders
/// of magnitude below anything measured) and keeps a settled bed as fast as a moving one.
/// The setting is per thread: the time loop and each parallel region call this.

#if defined(__SSE2__)
#include <pmmintrin.h>
#include <xmmintrin.h>
#endif

namespace janssen {

/// Sets flush-to-zero and denormals-are-zero for the calling thread (x86 SSE; a no-op elsewhere).
inline void flushSubnormalsToZero() {
#if defined(__SSE2__)
    _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
    _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
#endif
}

} // namespace janssen
