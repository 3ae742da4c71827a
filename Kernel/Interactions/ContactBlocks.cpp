#include "Interactions/ContactBlocks.h"
#include "Math/VectorClones.h"

#include <cmath>

// The block functions are compiled for SSE2, AVX2 and AVX-512 (Math/VectorClones.h).
//
// The speed depends on GCC vectorising the two loops below (with two lanes instead of eight, the
// settled bed ran at half the speed; Documentation/Performance.md). Small changes can stop it: folding the
// shared frictional part of the pair and wall loops into one helper returning a struct did. After a change,
// check that every variant still says "loop vectorized", with the release flags (-std=c++20 -O3 -fopenmp
// -fno-math-errno -ffp-contract=off, the Kernel and Eigen include folders) and -fopt-info-vec-optimized.

namespace janssen {

namespace {

/// One contact's k and gamma.
struct LaneLaw {
    double stiffness;
    double damping;
};

/// The law constants when every contact of the block shares one law: copied once into locals, so
/// the vector loop broadcasts them.
struct SharedLaw {
    explicit SharedLaw(const LinearViscoelasticFrictionLaw& law)
        : usesReducedMass(law.usesReducedMass() ? 1.0 : 0.0), referenceMass(law.referenceMass()),
          stiffnessPerMass(law.stiffnessPerMass()), dampingPerMass(law.dampingPerMass()),
          tangentialStiffnessRatio(law.tangentialStiffnessRatio()),
          tangentialDampingRatio(law.tangentialDampingRatio()), slidingFriction(law.slidingFriction()) {}
    LaneLaw normal(std::size_t, double effectiveMass) const {
        const double massScale = usesReducedMass != 0.0 ? effectiveMass : referenceMass;
        return {massScale * stiffnessPerMass, massScale * dampingPerMass};
    }
    double stiffnessRatio(std::size_t) const { return tangentialStiffnessRatio; }
    double dampingRatio(std::size_t) const { return tangentialDampingRatio; }
    double friction(std::size_t) const { return slidingFriction; }
    double usesReducedMass; // 1 or 0, a double so that the select vectorises
    double referenceMass, stiffnessPerMass, dampingPerMass, tangentialStiffnessRatio, tangentialDampingRatio,
        slidingFriction;
};

/// The law constants of each contact, from the block's lanes.
struct LawPerLane {
    const ContactLawLanes& lanes;
    LaneLaw normal(std::size_t k, double effectiveMass) const {
        const double massScale = lanes.usesReducedMass[k] != 0.0 ? effectiveMass : lanes.referenceMass[k];
        return {massScale * lanes.stiffnessPerMass[k], massScale * lanes.dampingPerMass[k]};
    }
    double stiffnessRatio(std::size_t k) const { return lanes.tangentialStiffnessRatio[k]; }
    double dampingRatio(std::size_t k) const { return lanes.tangentialDampingRatio[k]; }
    double friction(std::size_t k) const { return lanes.slidingFriction[k]; }
};

/// The tangential force of TangentialSpring.h's tangentialForce for one lane, its branches as
/// selects; (sx, sy, sz) is the spring, advanced in place.
struct LaneVector {
    double x, y, z;
};

[[gnu::always_inline]] inline LaneVector laneTangentialForce(double& sx, double& sy, double& sz, double nx,
                                                             double ny, double nz, double vx, double vy,
                                                             double vz, double stiffness, double damping,
                                                             double coulombLimit, double timeStep) {
    // Turn the spring into the tangent plane, keeping its length.
    const double lengthSquared = sx * sx + sy * sy + sz * sz;
    const double along = sx * nx + sy * ny + sz * nz;
    const double px = sx - along * nx;
    const double py = sy - along * ny;
    const double pz = sz - along * nz;
    const double projectedSquared = px * px + py * py + pz * pz;
    const double restore = std::sqrt(lengthSquared / projectedSquared);
    const bool rotate = lengthSquared > 0.0;
    const bool rescale = projectedSquared > 0.0;
    sx = rotate ? (rescale ? px * restore : px) : sx;
    sy = rotate ? (rescale ? py * restore : py) : sy;
    sz = rotate ? (rescale ? pz * restore : pz) : sz;
    // Stretch, then the trial force.
    sx = sx + vx * timeStep;
    sy = sy + vy * timeStep;
    sz = sz + vz * timeStep;
    double fx = -stiffness * sx - damping * vx;
    double fy = -stiffness * sy - damping * vy;
    double fz = -stiffness * sz - damping * vz;
    // Coulomb: on the limit, the spring is reset to the length that gives exactly the limit.
    const double forceSquared = fx * fx + fy * fy + fz * fz;
    const bool slides = forceSquared > coulombLimit * coulombLimit;
    const double cut = coulombLimit / std::sqrt(forceSquared);
    fx = slides ? fx * cut : fx;
    fy = slides ? fy * cut : fy;
    fz = slides ? fz * cut : fz;
    sx = slides ? -(fx + damping * vx) / stiffness : sx;
    sy = slides ? -(fy + damping * vy) / stiffness : sy;
    sz = slides ? -(fz + damping * vz) / stiffness : sz;
    return {fx, fy, fz};
}

template <bool Friction, class Law>
[[gnu::always_inline]] inline void evaluatePairs(PairContactBlock& b, const Law& laws, double timeStep) {
    const std::size_t count = b.count;
#pragma omp simd
    for (std::size_t k = 0; k < count; ++k) {
        const double distance = std::sqrt(b.distanceSquared[k]);
        const double nx = b.separationX[k] / distance;
        const double ny = b.separationY[k] / distance;
        const double nz = b.separationZ[k] / distance;
        const double overlap = b.radiusSum[k] - distance;
        const LaneLaw law = laws.normal(k, 1.0 / b.inverseMassSum[k]);
        const double armI = b.radiusI[k] - 0.5 * overlap;
        if constexpr (Friction) {
            const double armJ = b.radiusJ[k] - 0.5 * overlap;
            // relative velocity at the contact point: v_i - v_j - (a_i w_i + a_j w_j) x n
            const double wx = armI * b.angularVelocityIX[k] + armJ * b.angularVelocityJX[k];
            const double wy = armI * b.angularVelocityIY[k] + armJ * b.angularVelocityJY[k];
            const double wz = armI * b.angularVelocityIZ[k] + armJ * b.angularVelocityJZ[k];
            const double vx = b.velocityDifferenceX[k] - (wy * nz - wz * ny);
            const double vy = b.velocityDifferenceY[k] - (wz * nx - wx * nz);
            const double vz = b.velocityDifferenceZ[k] - (wx * ny - wy * nx);
            const double normalVelocity = vx * nx + vy * ny + vz * nz;
            const double normalForce = law.stiffness * overlap - law.damping * normalVelocity;
            const LaneVector tangential = laneTangentialForce(
                b.springX[k], b.springY[k], b.springZ[k], nx, ny, nz, vx - normalVelocity * nx,
                vy - normalVelocity * ny, vz - normalVelocity * nz, laws.stiffnessRatio(k) * law.stiffness,
                laws.dampingRatio(k) * law.damping, laws.friction(k) * std::abs(normalForce), timeStep);
            b.forceX[k] = normalForce * nx + tangential.x;
            b.forceY[k] = normalForce * ny + tangential.y;
            b.forceZ[k] = normalForce * nz + tangential.z;
            const double leverX = ny * tangential.z - nz * tangential.y;
            const double leverY = nz * tangential.x - nx * tangential.z;
            const double leverZ = nx * tangential.y - ny * tangential.x;
            b.torqueIX[k] = -(armI * leverX);
            b.torqueIY[k] = -(armI * leverY);
            b.torqueIZ[k] = -(armI * leverZ);
            b.torqueJX[k] = -(armJ * leverX);
            b.torqueJY[k] = -(armJ * leverY);
            b.torqueJZ[k] = -(armJ * leverZ);
        } else {
            const double normalVelocity =
                b.velocityDifferenceX[k] * nx + b.velocityDifferenceY[k] * ny + b.velocityDifferenceZ[k] * nz;
            const double normalForce = law.stiffness * overlap - law.damping * normalVelocity;
            b.forceX[k] = normalForce * nx;
            b.forceY[k] = normalForce * ny;
            b.forceZ[k] = normalForce * nz;
        }
    }
}

template <bool Friction, class Law>
[[gnu::always_inline]] inline void evaluateWalls(WallContactBlock& b, const Law& laws, const Vec3& wallNormal,
                                                 const Vec3& wallOrigin, double timeStep) {
    // n points from the wall into the particle: minus the wall's outward normal.
    const double nx = -wallNormal.x();
    const double ny = -wallNormal.y();
    const double nz = -wallNormal.z();
    const double ox = wallOrigin.x();
    const double oy = wallOrigin.y();
    const double oz = wallOrigin.z();
    const std::size_t count = b.count;
#pragma omp simd
    for (std::size_t k = 0; k < count; ++k) {
        const double overlap = b.overlap[k];
        const LaneLaw law = laws.normal(k, b.mass[k]);
        const double arm = b.radius[k] - 0.5 * overlap;
        double fx;
        double fy;
        double fz;
        if constexpr (Friction) {
            // v_i - v_wall - a_i (w_i x n)
            const double wx = b.angularVelocityX[k];
            const double wy = b.angularVelocityY[k];
            const double wz = b.angularVelocityZ[k];
            const double vx = b.velocityDifferenceX[k] - arm * (wy * nz - wz * ny);
            const double vy = b.velocityDifferenceY[k] - arm * (wz * nx - wx * nz);
            const double vz = b.velocityDifferenceZ[k] - arm * (wx * ny - wy * nx);
            const double normalVelocity = vx * nx + vy * ny + vz * nz;
            const double normalForce = law.stiffness * overlap - law.damping * normalVelocity;
            const LaneVector tangential = laneTangentialForce(
                b.springX[k], b.springY[k], b.springZ[k], nx, ny, nz, vx - normalVelocity * nx,
                vy - normalVelocity * ny, vz - normalVelocity * nz, laws.stiffnessRatio(k) * law.stiffness,
                laws.dampingRatio(k) * law.damping, laws.friction(k) * std::abs(normalForce), timeStep);
            fx = normalForce * nx + tangential.x;
            fy = normalForce * ny + tangential.y;
            fz = normalForce * nz + tangential.z;
            const double leverX = ny * tangential.z - nz * tangential.y;
            const double leverY = nz * tangential.x - nx * tangential.z;
            const double leverZ = nx * tangential.y - ny * tangential.x;
            b.torqueX[k] = -(arm * leverX);
            b.torqueY[k] = -(arm * leverY);
            b.torqueZ[k] = -(arm * leverZ);
        } else {
            const double normalVelocity =
                b.velocityDifferenceX[k] * nx + b.velocityDifferenceY[k] * ny + b.velocityDifferenceZ[k] * nz;
            const double normalForce = law.stiffness * overlap - law.damping * normalVelocity;
            fx = normalForce * nx;
            fy = normalForce * ny;
            fz = normalForce * nz;
        }
        b.forceX[k] = fx;
        b.forceY[k] = fy;
        b.forceZ[k] = fz;
        // The wall's torque about its origin, from the contact point x_i - a_i n.
        const double rx = (b.positionX[k] - arm * nx) - ox;
        const double ry = (b.positionY[k] - arm * ny) - oy;
        const double rz = (b.positionZ[k] - arm * nz) - oz;
        b.wallTorqueX[k] = ry * fz - rz * fy;
        b.wallTorqueY[k] = rz * fx - rx * fz;
        b.wallTorqueZ[k] = rx * fy - ry * fx;
    }
}

} // namespace

JANSSEN_VECTOR_CLONES void evaluatePairBlock(PairContactBlock& block, bool friction, double timeStep) {
    block.law.settle(block.count);
    if (block.law.shared != nullptr) {
        const SharedLaw law(*block.law.shared);
        friction ? evaluatePairs<true>(block, law, timeStep) : evaluatePairs<false>(block, law, timeStep);
    } else {
        const LawPerLane law{block.law};
        friction ? evaluatePairs<true>(block, law, timeStep) : evaluatePairs<false>(block, law, timeStep);
    }
}

JANSSEN_VECTOR_CLONES void evaluateWallBlock(WallContactBlock& block, const InfiniteWall& wall, bool friction,
                                             double timeStep) {
    block.law.settle(block.count);
    const Vec3& n = wall.normal();
    const Vec3& o = wall.origin();
    if (block.law.shared != nullptr) {
        const SharedLaw law(*block.law.shared);
        friction ? evaluateWalls<true>(block, law, n, o, timeStep)
                 : evaluateWalls<false>(block, law, n, o, timeStep);
    } else {
        const LawPerLane law{block.law};
        friction ? evaluateWalls<true>(block, law, n, o, timeStep)
                 : evaluateWalls<false>(block, law, n, o, timeStep);
    }
}

} // namespace janssen
