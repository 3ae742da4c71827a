#pragma once
/// \file CGFunctions.h
/// The coarse-graining kernels phi: smooth, localised weights with unit integral that turn particle
/// quantities into fields, e.g. rho(r) = sum_i m_i phi(r - r_i).
///
/// A kernel is used in D = 0..3 resolved dimensions (see CGCoordinates.h) and is normalised in D
/// dimensions: its integral over R^D is one. The offsets passed in hold the resolved components
/// only; the averaged components must be zero (the CG grid takes care of this).
///
/// - GaussianFunction(w): exp(-r^2 / 2w^2), cut off at c = 3w and normalised over the truncated
///   ball (so the integral is exactly one, and the value jumps to zero at the cutoff by 1.1 %).
/// - LucyFunction(c): the quartic polynomial 1 - 6(r/c)^2 + 8(r/c)^3 - 3(r/c)^4, zero with two
///   vanishing derivatives at the cutoff c. Its 1-D standard deviation is c sqrt(2/21) = 0.309 c,
///   so Lucy with c = 3.24 w matches a Gaussian of width w.
/// - HeavisideFunction(h): the box |r_k| <= h in each resolved direction, value 1/(2h)^D: plain
///   bin averages when the grid spacing is 2h.
///
/// Each kernel also gives the exact line integral along a segment, int phi(start + s (end - start))
/// ds over s in [sBegin, sEnd], which spreads a contact force over its branch vector (contact stress).

#include "Math/Vec3.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <variant>

namespace janssen {

namespace cg_detail {

/// A segment p(s) = start + s (end - start), s in [sBegin, sEnd], seen from the origin: with v the
/// arc length measured from the point of the line closest to the origin, |p|^2 = v^2 + b.
struct SegmentFromOrigin {
    double length = 0.0;         ///< |end - start|
    double closestSquared = 0.0; ///< b, the squared distance of the line from the origin
    double vBegin = 0.0;         ///< v at sBegin
    double vEnd = 0.0;           ///< v at sEnd
};

inline SegmentFromOrigin describeSegment(const Vec3& start, const Vec3& end, double sBegin, double sEnd) {
    SegmentFromOrigin segment;
    const Vec3 direction = end - start;
    segment.length = direction.norm();
    const double closestArc = -start.dot(direction) / segment.length; // v = 0 is here, measured from s = 0
    segment.closestSquared = std::max(0.0, start.squaredNorm() - closestArc * closestArc);
    segment.vBegin = sBegin * segment.length - closestArc;
    segment.vEnd = sEnd * segment.length - closestArc;
    return segment;
}

/// Clips [vBegin, vEnd] to the part of the line inside the ball |p| < cutoff. Returns false if no
/// part is inside.
inline bool clipToBall(SegmentFromOrigin& segment, double cutoff) {
    const double halfChordSquared = cutoff * cutoff - segment.closestSquared;
    if (halfChordSquared <= 0.0) {
        return false;
    }
    const double halfChord = std::sqrt(halfChordSquared);
    segment.vBegin = std::max(segment.vBegin, -halfChord);
    segment.vEnd = std::min(segment.vEnd, halfChord);
    return segment.vBegin < segment.vEnd;
}

/// Segments much shorter than the kernel see a constant kernel: phi(midpoint) times the s-interval.
/// This also avoids dividing by a vanishing length.
inline bool isPointLike(const Vec3& start, const Vec3& end, double cutoff) {
    return (end - start).squaredNorm() < 1e-24 * cutoff * cutoff;
}

inline void checkDimensions(int dimensions) {
    if (dimensions < 0 || dimensions > 3) {
        throw std::invalid_argument("CG kernel: the number of resolved dimensions must be in [0, 3]");
    }
}

} // namespace cg_detail

/// The truncated Gaussian of width (standard deviation) w, cut off at 3w.
class GaussianFunction {
public:
    /// The cutoff in units of the width: c = 3w.
    static constexpr double cutoffInWidths = 3.0;

    /// A Gaussian of standard deviation `width` [m]; throws std::invalid_argument unless it is positive and
    /// finite.
    explicit GaussianFunction(double width) : width_(width) {
        if (!(width > 0.0) || !std::isfinite(width)) {
            throw std::invalid_argument("Gaussian CG kernel: width must be in (0, inf) m");
        }
        const double c = cutoffInWidths;
        const double tail = std::exp(-0.5 * c * c);
        const double erfCut = std::erf(c / std::numbers::sqrt2);
        // Integral of exp(-r^2/2w^2) over the ball r < 3w in D dimensions.
        const double integral1 = std::sqrt(2.0 * std::numbers::pi) * width * erfCut;
        const double integral2 = 2.0 * std::numbers::pi * width * width * (1.0 - tail);
        const double integral3 = std::pow(2.0 * std::numbers::pi * width * width, 1.5) *
                                 (erfCut - std::sqrt(2.0 / std::numbers::pi) * c * tail);
        normalisation_ = {1.0, 1.0 / integral1, 1.0 / integral2, 1.0 / integral3};
        inverseTwoWidthSquared_ = 0.5 / (width * width);
    }

    /// The standard deviation w [m].
    double width() const { return width_; }
    /// The distance from which on the kernel is zero, 3w [m].
    double cutoff() const { return cutoffInWidths * width_; }
    /// The prefactor that makes the D-dimensional integral one (1 for D = 0).
    double normalisation(int dimensions) const {
        return normalisation_.at(static_cast<std::size_t>(dimensions));
    }

    /// phi(offset) in `dimensions` resolved dimensions; zero at and beyond the cutoff.
    double value(const Vec3& offset, int dimensions) const {
        const double distanceSquared = offset.squaredNorm();
        const double c = cutoff();
        if (distanceSquared >= c * c) {
            return 0.0;
        }
        return normalisation_[static_cast<std::size_t>(dimensions)] *
               std::exp(-distanceSquared * inverseTwoWidthSquared_);
    }

    /// int_{sBegin}^{sEnd} phi(start + s (end - start)) ds, exactly (error functions).
    double lineIntegral(const Vec3& start, const Vec3& end, int dimensions, double sBegin = 0.0,
                        double sEnd = 1.0) const {
        if (cg_detail::isPointLike(start, end, cutoff())) {
            return value(0.5 * (start + end), dimensions) * (sEnd - sBegin);
        }
        auto segment = cg_detail::describeSegment(start, end, sBegin, sEnd);
        if (!cg_detail::clipToBall(segment, cutoff())) {
            return 0.0;
        }
        // int exp(-(v^2 + b)/2w^2) dv = exp(-b/2w^2) sqrt(pi/2) w [erf(v/(sqrt2 w))], and ds = dv / length.
        const double scale = std::numbers::sqrt2 * width_;
        const double alongLine = std::sqrt(0.5 * std::numbers::pi) * width_ *
                                 (std::erf(segment.vEnd / scale) - std::erf(segment.vBegin / scale));
        // In 1-D profiles the line passes through the point (b = 0): skip exp(0).
        const double acrossLine =
            segment.closestSquared > 0.0 ? std::exp(-segment.closestSquared * inverseTwoWidthSquared_) : 1.0;
        return normalisation_[static_cast<std::size_t>(dimensions)] * acrossLine * alongLine / segment.length;
    }

    /// A one-line description, for file headers.
    std::string description() const { return "Gaussian(w = " + std::to_string(width_) + " m, cutoff 3w)"; }

private:
    double width_;
    double inverseTwoWidthSquared_ = 0.0;
    std::array<double, 4> normalisation_{};
};

/// Lucy's quartic kernel with cutoff c.
class LucyFunction {
public:
    /// Lucy's kernel with cutoff `cutoff` [m]; throws std::invalid_argument unless it is positive and finite.
    explicit LucyFunction(double cutoff) : cutoff_(cutoff) {
        if (!(cutoff > 0.0) || !std::isfinite(cutoff)) {
            throw std::invalid_argument("Lucy CG kernel: cutoff must be in (0, inf) m");
        }
        // The integral of the polynomial over the ball r < c is 4c/5, pi c^2/5, 16 pi c^3/105.
        normalisation_ = {1.0, 5.0 / (4.0 * cutoff), 5.0 / (std::numbers::pi * cutoff * cutoff),
                          105.0 / (16.0 * std::numbers::pi * cutoff * cutoff * cutoff)};
    }

    /// The distance c at which the kernel reaches zero [m].
    double cutoff() const { return cutoff_; }
    /// The prefactor that makes the D-dimensional integral one (1 for D = 0).
    double normalisation(int dimensions) const {
        return normalisation_.at(static_cast<std::size_t>(dimensions));
    }

    /// phi(offset) in `dimensions` resolved dimensions; zero for |offset| >= c.
    double value(const Vec3& offset, int dimensions) const {
        const double rho = offset.norm() / cutoff_;
        if (rho >= 1.0) {
            return 0.0;
        }
        const double rho2 = rho * rho;
        return normalisation_[static_cast<std::size_t>(dimensions)] *
               (1.0 + rho2 * (-6.0 + rho * (8.0 - 3.0 * rho)));
    }

    /// int_{sBegin}^{sEnd} phi(start + s (end - start)) ds, exactly. With |p|^2 = v^2 + b, the even
    /// powers of r are polynomials in v and the cubic term integrates to
    ///     int (v^2 + b)^(3/2) dv = v (2v^2 + 5b) sqrt(v^2 + b) / 8 + 3 b^2 asinh(v / sqrt b) / 8.
    double lineIntegral(const Vec3& start, const Vec3& end, int dimensions, double sBegin = 0.0,
                        double sEnd = 1.0) const {
        if (cg_detail::isPointLike(start, end, cutoff_)) {
            return value(0.5 * (start + end), dimensions) * (sEnd - sBegin);
        }
        auto segment = cg_detail::describeSegment(start, end, sBegin, sEnd);
        if (!cg_detail::clipToBall(segment, cutoff_)) {
            return 0.0;
        }
        const double b = segment.closestSquared;
        const double c = cutoff_;
        auto antiderivative = [b, c](double v) {
            const double v2 = v * v;
            const double even2 = (v2 * v / 3.0 + b * v) / (c * c); // int r^2 / c^2
            const double even4 =
                (v2 * v2 * v / 5.0 + 2.0 * b * v2 * v / 3.0 + b * b * v) / (c * c * c * c); // r^4 / c^4
            const double cubic = (b > 0.0 ? v * (2.0 * v2 + 5.0 * b) * std::sqrt(v2 + b) / 8.0 +
                                                3.0 * b * b * std::asinh(v / std::sqrt(b)) / 8.0
                                          : v2 * v * std::abs(v) / 4.0) /
                                 (c * c * c); // int r^3 / c^3
            return v - 6.0 * even2 + 8.0 * cubic - 3.0 * even4;
        };
        return normalisation_[static_cast<std::size_t>(dimensions)] *
               (antiderivative(segment.vEnd) - antiderivative(segment.vBegin)) / segment.length;
    }

    /// A one-line description, for file headers.
    std::string description() const { return "Lucy(c = " + std::to_string(cutoff_) + " m)"; }

private:
    double cutoff_;
    std::array<double, 4> normalisation_{};
};

/// The box kernel: 1/(2h)^D where every resolved component of the offset lies in (-h, h], else 0.
/// The half-open interval puts a particle on a bin boundary into exactly one bin.
class HeavisideFunction {
public:
    /// The box of half width `halfWidth` [m]; throws std::invalid_argument unless it is positive and finite.
    explicit HeavisideFunction(double halfWidth) : halfWidth_(halfWidth) {
        if (!(halfWidth > 0.0) || !std::isfinite(halfWidth)) {
            throw std::invalid_argument("Heaviside CG kernel: half width must be in (0, inf) m");
        }
        const double inverseWidth = 0.5 / halfWidth;
        normalisation_ = {1.0, inverseWidth, inverseWidth * inverseWidth,
                          inverseWidth * inverseWidth * inverseWidth};
    }

    /// The half width h [m].
    double halfWidth() const { return halfWidth_; }
    /// The box reaches h along each axis; the grid uses this to find the points it touches.
    double cutoff() const { return halfWidth_; }
    /// 1/(2h)^D, the kernel's value inside the box (1 for D = 0).
    double normalisation(int dimensions) const {
        return normalisation_.at(static_cast<std::size_t>(dimensions));
    }

    /// 1/(2h)^D if every component of the offset lies in (-h, h], else 0.
    double value(const Vec3& offset, int dimensions) const {
        for (int k = 0; k < 3; ++k) {
            if (!(offset[k] > -halfWidth_ && offset[k] <= halfWidth_)) {
                return 0.0;
            }
        }
        return normalisation_[static_cast<std::size_t>(dimensions)];
    }

    /// The length of the s-interval inside the box times 1/(2h)^D.
    double lineIntegral(const Vec3& start, const Vec3& end, int dimensions, double sBegin = 0.0,
                        double sEnd = 1.0) const {
        double low = sBegin;
        double high = sEnd;
        for (int k = 0; k < 3 && low < high; ++k) {
            const double slope = end[k] - start[k];
            if (slope == 0.0) {
                if (!(start[k] > -halfWidth_ && start[k] <= halfWidth_)) {
                    return 0.0;
                }
                continue;
            }
            const double atLowerFace = (-halfWidth_ - start[k]) / slope;
            const double atUpperFace = (halfWidth_ - start[k]) / slope;
            low = std::max(low, std::min(atLowerFace, atUpperFace));
            high = std::min(high, std::max(atLowerFace, atUpperFace));
        }
        return high > low ? normalisation_[static_cast<std::size_t>(dimensions)] * (high - low) : 0.0;
    }

    /// A one-line description, for file headers.
    std::string description() const { return "Heaviside(h = " + std::to_string(halfWidth_) + " m)"; }

private:
    double halfWidth_;
    std::array<double, 4> normalisation_{};
};

/// Any of the kernels, as a value. The evaluation loops dispatch on it once, not per point.
using CGFunction = std::variant<GaussianFunction, LucyFunction, HeavisideFunction>;

/// The cutoff of whichever kernel `function` holds.
inline double cutoffOf(const CGFunction& function) {
    return std::visit([](const auto& f) { return f.cutoff(); }, function);
}
/// The description of whichever kernel `function` holds.
inline std::string describe(const CGFunction& function) {
    return std::visit([](const auto& f) { return f.description(); }, function);
}
/// phi(offset) of the kernel `function` holds; throws std::invalid_argument unless 0 <= dimensions <= 3.
inline double valueOf(const CGFunction& function, const Vec3& offset, int dimensions) {
    cg_detail::checkDimensions(dimensions);
    return std::visit([&](const auto& f) { return f.value(offset, dimensions); }, function);
}
/// The line integral of the kernel `function` holds along start + s (end - start), s in [sBegin, sEnd];
/// checks `dimensions` like valueOf.
inline double lineIntegralOf(const CGFunction& function, const Vec3& start, const Vec3& end, int dimensions,
                             double sBegin = 0.0, double sEnd = 1.0) {
    cg_detail::checkDimensions(dimensions);
    return std::visit([&](const auto& f) { return f.lineIntegral(start, end, dimensions, sBegin, sEnd); },
                      function);
}

} // namespace janssen
