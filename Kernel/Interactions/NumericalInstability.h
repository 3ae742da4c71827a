#pragma once
/// \file NumericalInstability.h
/// Thrown when the state has blown up (a non-finite value, or overlaps no physical contact reaches):
/// the run must stop, report and dump its state, never write NaN as if it were a result.

#include <stdexcept>
#include <string>

namespace janssen {

/// Thrown when the state has blown up (see the file comment); DPMBase::solve reports it and returns 3.
class NumericalInstability : public std::runtime_error {
public:
    /// `what` says what blew up, where and when.
    explicit NumericalInstability(const std::string& what) : std::runtime_error(what) {}
};

} // namespace janssen
