#pragma once
/// \file BenchmarkCores.h
/// The cores a benchmark may run on, and keeping a thread on one of them (Linux).

#include <pthread.h>
#include <sched.h>

#include <cstddef>
#include <vector>

/// The first `most` cores this process may run on, in increasing order (fewer if it may run on
/// fewer; none if the affinity cannot be read).
inline std::vector<int> allowedCores(std::size_t most) {
    std::vector<int> cores;
    cpu_set_t allowed;
    CPU_ZERO(&allowed);
    if (sched_getaffinity(0, sizeof(allowed), &allowed) == 0) {
        for (int core = 0; core < CPU_SETSIZE && cores.size() < most; ++core) {
            if (CPU_ISSET(core, &allowed)) {
                cores.push_back(core);
            }
        }
    }
    return cores;
}

/// Keeps the calling thread on `core`.
inline void pinCallingThreadTo(int core) {
    cpu_set_t only;
    CPU_ZERO(&only);
    CPU_SET(core, &only);
    pthread_setaffinity_np(pthread_self(), sizeof(only), &only);
}
