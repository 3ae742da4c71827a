#include "Parallel/CoreSeparation.h"

namespace janssen {

#ifdef __linux__

CoreSeparation::CoreSeparation(unsigned teamSize) {
    CPU_ZERO(&allowed_);
    enabled_ = teamSize > 1 && sched_getaffinity(0, sizeof(allowed_), &allowed_) == 0 &&
               CPU_COUNT(&allowed_) >= static_cast<int>(teamSize);
}

int CoreSeparation::currentCore() {
    return sched_getcpu();
}

bool CoreSeparation::moveOffCore(int memberZeroCore) const {
    if (!enabled_ || memberZeroCore < 0 || memberZeroCore >= CPU_SETSIZE || currentCore() != memberZeroCore) {
        return false;
    }
    cpu_set_t elsewhere = allowed_;
    CPU_CLR(memberZeroCore, &elsewhere);
    // A failure (a core taken from the process since) leaves the worker where it is: slower, not
    // wrong.
    return CPU_COUNT(&elsewhere) > 0 && sched_setaffinity(0, sizeof(elsewhere), &elsewhere) == 0;
}

#else

CoreSeparation::CoreSeparation(unsigned) {}

int CoreSeparation::currentCore() {
    return -1;
}

bool CoreSeparation::moveOffCore(int) const {
    return false;
}

#endif

} // namespace janssen
