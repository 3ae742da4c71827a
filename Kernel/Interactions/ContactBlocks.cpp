#include "Interactions/ContactBlocks.h"
#include "Math/VectorClones.h"

#include <cmath>

// The block functions are compiled for SSE2, AVX2 and AVX-512 (Math/VectorClones.h).
//
// With friction each block takes two passes: the vector loop evaluates every contact as if it sticks,
// and the Coulomb pass then corrects the few whose sticking force exceeds the limit, lane by lane
// (CoulombLanes in ContactBlocks.h). The limit's square root and four divisions are then paid
// only where a contact slides; on a processor with slow vector division (the 2.6 GHz Xeon of
// 2026-12-14) that was a tenth of the paper's bed's step. Each lane still performs exactly the
// scalar kernel's operations, so the results keep their bits.
//
// The speed depends on GCC vectorising the two loops below (with two lanes instead of eight, the
// settled bed ran at half the speed; Documentation/PerformanceLog.md). Small changes can stop it: folding the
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

/// A lane's vector (x, y, z).
struct LaneVector {
    double x, y, z;
};

/// The sticking part of TangentialSpring.h's tangentialForce for lane k, its branches as selects:
/// the spring (b.springX[k], ...) turned into the tangent plane, keeping its length, and stretched
/// by v_t dt; the force if the contact sticks, -k_t xi - gamma_t v_t, and what the Coulomb pass
/// needs go to b.coulomb. Returns the sticking force.
template <class Block>
[[gnu::always_inline]] inline LaneVector
laneStickingForce(Block& b, std::size_t k, double nx, double ny, double nz, double vx, double vy, double vz,
                  double stiffness, double damping, double coulombLimit, double timeStep) {
    double sx = b.springX[k];
    double sy = b.springY[k];
    double sz = b.springZ[k];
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
    sx = sx + vx * timeStep;
    sy = sy + vy * timeStep;
    sz = sz + vz * timeStep;
    b.springX[k] = sx;
    b.springY[k] = sy;
    b.springZ[k] = sz;
    const double dampingX = damping * vx;
    const double dampingY = damping * vy;
    const double dampingZ = damping * vz;
    const LaneVector force{-stiffness * sx - dampingX, -stiffness * sy - dampingY,
                           -stiffness * sz - dampingZ};
    CoulombLanes& c = b.coulomb;
    c.stickingX[k] = force.x;
    c.stickingY[k] = force.y;
    c.stickingZ[k] = force.z;
    c.dampingX[k] = dampingX;
    c.dampingY[k] = dampingY;
    c.dampingZ[k] = dampingZ;
    c.stiffness[k] = stiffness;
    c.limit[k] = coulombLimit;
    const double forceSquared = force.x * force.x + force.y * force.y + force.z * force.z;
    c.slides[k] = forceSquared > coulombLimit * coulombLimit ? 1.0 : 0.0;
    return force;
}

/// The Coulomb limit of tangentialForce for lane k of a block whose sticking force exceeds it:
/// the force is scaled back onto the limit and the spring reset to the length that gives exactly
/// that force, xi = -(f_t + gamma_t v_t) / k_t. Returns the tangential force.
template <class Block>
[[gnu::always_inline]] inline LaneVector laneSlidingForce(Block& b, std::size_t k) {
    const CoulombLanes& c = b.coulomb;
    LaneVector force{c.stickingX[k], c.stickingY[k], c.stickingZ[k]};
    const double forceSquared = force.x * force.x + force.y * force.y + force.z * force.z;
    const double cut = c.limit[k] / std::sqrt(forceSquared);
    force.x = force.x * cut;
    force.y = force.y * cut;
    force.z = force.z * cut;
    b.springX[k] = -(force.x + c.dampingX[k]) / c.stiffness[k];
    b.springY[k] = -(force.y + c.dampingY[k]) / c.stiffness[k];
    b.springZ[k] = -(force.z + c.dampingZ[k]) / c.stiffness[k];
    return force;
}

/// The lanes [0, count) whose sticking force exceeds the Coulomb limit, in increasing order;
/// returns how many.
[[gnu::always_inline]] inline std::size_t slidingLanes(const CoulombLanes& c, std::size_t count,
                                                       std::uint8_t* lanes) {
    std::size_t sliding = 0;
    for (std::size_t k = 0; k < count; ++k) {
        lanes[sliding] = static_cast<std::uint8_t>(k);
        sliding += c.slides[k] != 0.0 ? 1 : 0;
    }
    return sliding;
}

/// n x f_t, whose product with a lever arm (and a minus) is a contact's torque.
[[gnu::always_inline]] inline LaneVector normalCross(double nx, double ny, double nz,
                                                     const LaneVector& tangential) {
    return {ny * tangential.z - nz * tangential.y, nz * tangential.x - nx * tangential.z,
            nx * tangential.y - ny * tangential.x};
}

/// Force and torques of lane k from its normal force and tangential force (the pair loop's last
/// lines, shared by its vector pass and the Coulomb pass).
[[gnu::always_inline]] inline void storePairResult(PairContactBlock& b, std::size_t k, double normalForce,
                                                   double nx, double ny, double nz, double armI, double armJ,
                                                   const LaneVector& tangential) {
    b.forceX[k] = normalForce * nx + tangential.x;
    b.forceY[k] = normalForce * ny + tangential.y;
    b.forceZ[k] = normalForce * nz + tangential.z;
    const LaneVector lever = normalCross(nx, ny, nz, tangential);
    b.torqueIX[k] = -(armI * lever.x);
    b.torqueIY[k] = -(armI * lever.y);
    b.torqueIZ[k] = -(armI * lever.z);
    b.torqueJX[k] = -(armJ * lever.x);
    b.torqueJY[k] = -(armJ * lever.y);
    b.torqueJZ[k] = -(armJ * lever.z);
}

template <bool Friction, class Law>
[[gnu::always_inline]] inline void evaluatePairs(PairContactBlock& b, const Law& laws, double timeStep) {
    const std::size_t count = b.count;
#pragma omp simd
    for (std::size_t k = 0; k < count; ++k) {
        const double sx = b.separationX[k];
        const double sy = b.separationY[k];
        const double sz = b.separationZ[k];
        const double distance = std::sqrt(sx * sx + sy * sy + sz * sz);
        const double nx = sx / distance;
        const double ny = sy / distance;
        const double nz = sz / distance;
        const double overlap = (b.radiusI[k] + b.radiusJ[k]) - distance;
        const LaneLaw law = laws.normal(k, b.reducedMass[k]);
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
            const LaneVector sticking = laneStickingForce(
                b, k, nx, ny, nz, vx - normalVelocity * nx, vy - normalVelocity * ny,
                vz - normalVelocity * nz, laws.stiffnessRatio(k) * law.stiffness,
                laws.dampingRatio(k) * law.damping, laws.friction(k) * std::abs(normalForce), timeStep);
            storePairResult(b, k, normalForce, nx, ny, nz, armI, armJ, sticking);
            CoulombLanes& c = b.coulomb;
            c.normalForce[k] = normalForce;
            c.normalX[k] = nx;
            c.normalY[k] = ny;
            c.normalZ[k] = nz;
            c.armOfFirst[k] = armI;
            c.armOfSecond[k] = armJ;
        } else {
            const double normalVelocity =
                b.velocityDifferenceX[k] * nx + b.velocityDifferenceY[k] * ny + b.velocityDifferenceZ[k] * nz;
            const double normalForce = law.stiffness * overlap - law.damping * normalVelocity;
            b.forceX[k] = normalForce * nx;
            b.forceY[k] = normalForce * ny;
            b.forceZ[k] = normalForce * nz;
        }
    }
    if constexpr (Friction) {
        // The Coulomb pass: the sliding contacts' forces, torques and springs replaced.
        std::uint8_t lanes[PairContactBlock::capacity];
        const std::size_t sliding = slidingLanes(b.coulomb, count, lanes);
        for (std::size_t q = 0; q < sliding; ++q) {
            const std::size_t k = lanes[q];
            const CoulombLanes& c = b.coulomb;
            storePairResult(b, k, c.normalForce[k], c.normalX[k], c.normalY[k], c.normalZ[k], c.armOfFirst[k],
                            c.armOfSecond[k], laneSlidingForce(b, k));
        }
    }
}

/// The wall's torque about its origin for lane k, from the contact point x_i - a_i n and the force.
[[gnu::always_inline]] inline void storeWallTorque(WallContactBlock& b, std::size_t k, double nx, double ny,
                                                   double nz, double ox, double oy, double oz, double arm,
                                                   double fx, double fy, double fz) {
    const double rx = (b.positionX[k] - arm * nx) - ox;
    const double ry = (b.positionY[k] - arm * ny) - oy;
    const double rz = (b.positionZ[k] - arm * nz) - oz;
    b.wallTorqueX[k] = ry * fz - rz * fy;
    b.wallTorqueY[k] = rz * fx - rx * fz;
    b.wallTorqueZ[k] = rx * fy - ry * fx;
}

/// Force, torque and wall torque of wall-contact lane k from its normal and tangential forces.
[[gnu::always_inline]] inline void storeWallResult(WallContactBlock& b, std::size_t k, double normalForce,
                                                   double nx, double ny, double nz, double ox, double oy,
                                                   double oz, double arm, const LaneVector& tangential) {
    const double fx = normalForce * nx + tangential.x;
    const double fy = normalForce * ny + tangential.y;
    const double fz = normalForce * nz + tangential.z;
    b.forceX[k] = fx;
    b.forceY[k] = fy;
    b.forceZ[k] = fz;
    const LaneVector lever = normalCross(nx, ny, nz, tangential);
    b.torqueX[k] = -(arm * lever.x);
    b.torqueY[k] = -(arm * lever.y);
    b.torqueZ[k] = -(arm * lever.z);
    storeWallTorque(b, k, nx, ny, nz, ox, oy, oz, arm, fx, fy, fz);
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
            const LaneVector sticking = laneStickingForce(
                b, k, nx, ny, nz, vx - normalVelocity * nx, vy - normalVelocity * ny,
                vz - normalVelocity * nz, laws.stiffnessRatio(k) * law.stiffness,
                laws.dampingRatio(k) * law.damping, laws.friction(k) * std::abs(normalForce), timeStep);
            storeWallResult(b, k, normalForce, nx, ny, nz, ox, oy, oz, arm, sticking);
            b.coulomb.normalForce[k] = normalForce;
            b.coulomb.armOfFirst[k] = arm;
        } else {
            const double normalVelocity =
                b.velocityDifferenceX[k] * nx + b.velocityDifferenceY[k] * ny + b.velocityDifferenceZ[k] * nz;
            const double normalForce = law.stiffness * overlap - law.damping * normalVelocity;
            const double fx = normalForce * nx;
            const double fy = normalForce * ny;
            const double fz = normalForce * nz;
            b.forceX[k] = fx;
            b.forceY[k] = fy;
            b.forceZ[k] = fz;
            storeWallTorque(b, k, nx, ny, nz, ox, oy, oz, arm, fx, fy, fz);
        }
    }
    if constexpr (Friction) {
        // The Coulomb pass, as for the pairs.
        std::uint8_t lanes[WallContactBlock::capacity];
        const std::size_t sliding = slidingLanes(b.coulomb, count, lanes);
        for (std::size_t q = 0; q < sliding; ++q) {
            const std::size_t k = lanes[q];
            storeWallResult(b, k, b.coulomb.normalForce[k], nx, ny, nz, ox, oy, oz, b.coulomb.armOfFirst[k],
                            laneSlidingForce(b, k));
        }
    }
}

} // namespace

JANSSEN_VECTOR_CLONES void evaluatePairBlock(PairContactBlock& block,
                                             const LinearViscoelasticFrictionLaw* commonLaw, bool friction,
                                             double timeStep) {
    block.law.settle(block.count, commonLaw);
    if (block.law.shared != nullptr) {
        const SharedLaw law(*block.law.shared);
        friction ? evaluatePairs<true>(block, law, timeStep) : evaluatePairs<false>(block, law, timeStep);
    } else {
        const LawPerLane law{block.law};
        friction ? evaluatePairs<true>(block, law, timeStep) : evaluatePairs<false>(block, law, timeStep);
    }
}

JANSSEN_VECTOR_CLONES void evaluateWallBlock(WallContactBlock& block, const InfiniteWall& wall,
                                             const LinearViscoelasticFrictionLaw* commonLaw, bool friction,
                                             double timeStep) {
    block.law.settle(block.count, commonLaw);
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
