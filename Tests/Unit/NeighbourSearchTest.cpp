// The linked-cell Verlet lists against brute force. Right after a build the pair list holds exactly
// the pairs closer than r_i + r_j + skin (an O(N^2) search with the same comparison gives the same
// set); between builds every touching pair (closer than r_i + r_j) is still listed. The wall lists
// find every particle that overlaps a wall. Configurations: random, with polydispersity 0, 5 % and
// 50 %, overlaps allowed; particles placed exactly on linked-cell edges (and one ulp either side)
// and on the faces and corners of the particles' bounding box; then the particles move.

#include "DPMBase.h"
#include "Interactions/InteractionHandler.h"
#include "Interactions/LinkedCellGrid.h"
#include "Math/RandomGenerator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>
#include <string>
#include <utility>
#include <vector>

using namespace janssen;

namespace {

using PairSet = std::set<std::pair<std::uint32_t, std::uint32_t>>;

PairSet listedPairs(const PairList& list) {
    PairSet pairs;
    for (std::size_t i = 0; i + 1 < list.rowStart.size(); ++i) {
        for (std::uint32_t e = list.rowStart[i]; e < list.rowStart[i + 1]; ++e) {
            pairs.emplace(static_cast<std::uint32_t>(i), list.partner[e]);
        }
    }
    return pairs;
}

/// Pairs i < j with |x_i - x_j| < r_i + r_j + extra, by brute force, with the comparison the list
/// builder uses.
PairSet bruteForcePairs(const ParticleHandler& p, double extra) {
    PairSet pairs;
    for (std::uint32_t i = 0; i < p.size(); ++i) {
        for (std::uint32_t j = i + 1; j < p.size(); ++j) {
            const double reach = p.radius[i] + p.radius[j] + extra;
            if ((p.position[i] - p.position[j]).squaredNorm() < reach * reach) {
                pairs.emplace(i, j);
            }
        }
    }
    return pairs;
}

std::size_t bruteForceWallContacts(const ParticleHandler& p, const WallHandler& walls) {
    std::size_t count = 0;
    for (std::size_t w = 0; w < walls.size(); ++w) {
        for (std::size_t i = 0; i < p.size(); ++i) {
            if (p.radius[i] - walls[w].distance(p.position[i]) > 0.0) {
                ++count;
            }
        }
    }
    return count;
}

/// Checks the list invariants, reporting the first few violations. justBuilt: the lists were built
/// from the current positions.
void expectListMatchesBruteForce(const InteractionHandler& handler, const ParticleHandler& p,
                                 bool justBuilt) {
    const PairSet listed = listedPairs(handler.pairList());
    // Rows are sorted and hold only j > i.
    const PairList& list = handler.pairList();
    ASSERT_EQ(list.rowStart.size(), p.size() + 1);
    for (std::size_t i = 0; i < p.size(); ++i) {
        for (std::uint32_t e = list.rowStart[i]; e < list.rowStart[i + 1]; ++e) {
            ASSERT_GT(list.partner[e], i);
            if (e > list.rowStart[i]) {
                ASSERT_LT(list.partner[e - 1], list.partner[e]);
            }
        }
    }
    // Every touching pair is listed.
    std::size_t missing = 0;
    for (const auto& pair : bruteForcePairs(p, 0.0)) {
        if (!listed.contains(pair)) {
            if (++missing <= 5) {
                ADD_FAILURE() << "touching pair (" << pair.first << ", " << pair.second
                              << ") is not in the list";
            }
        }
    }
    EXPECT_EQ(missing, 0u);
    if (justBuilt) {
        // Right after a build: the list is exactly the set of pairs within r_i + r_j + skin.
        const PairSet expected = bruteForcePairs(p, handler.skin());
        std::size_t wrong = 0;
        for (const auto& pair : expected) {
            if (!listed.contains(pair) && ++wrong <= 5) {
                ADD_FAILURE() << "pair (" << pair.first << ", " << pair.second << ") within reach "
                              << "is not in the list";
            }
        }
        for (const auto& pair : listed) {
            if (!expected.contains(pair) && ++wrong <= 5) {
                ADD_FAILURE() << "listed pair (" << pair.first << ", " << pair.second << ") is beyond reach";
            }
        }
        EXPECT_EQ(wrong, 0u);
    }
}

LinearViscoelasticFrictionLaw elasticLaw() {
    LinearViscoelasticFrictionLaw::Parameters p;
    p.contactTime = 1e-3;
    p.restitution = 1.0;
    p.slidingFriction = 0.0;
    return LinearViscoelasticFrictionLaw(p);
}

/// Six walls around [0, L]^3.
void addBox(WallHandler& walls, SpeciesIndex species, double length) {
    walls.emplace<InfiniteWall>("bottom", species, Vec3(0, 0, -1), Vec3(0, 0, 0));
    walls.emplace<InfiniteWall>("top", species, Vec3(0, 0, 1), Vec3(0, 0, length));
    walls.emplace<InfiniteWall>("left", species, Vec3(-1, 0, 0), Vec3(0, 0, 0));
    walls.emplace<InfiniteWall>("right", species, Vec3(1, 0, 0), Vec3(length, 0, 0));
    walls.emplace<InfiniteWall>("front", species, Vec3(0, -1, 0), Vec3(0, 0, 0));
    walls.emplace<InfiniteWall>("back", species, Vec3(0, 1, 0), Vec3(0, length, 0));
}

class NeighbourSearchTest : public ::testing::TestWithParam<double> {};

std::string polydispersityName(const ::testing::TestParamInfo<double>& param) {
    char name[16];
    std::snprintf(name, sizeof name, "p%d", static_cast<int>(std::lround(100.0 * param.param)));
    return name;
}

} // namespace

TEST_P(NeighbourSearchTest, RandomConfigurationWithCellEdgeParticles) {
    // 400 random spheres (mean d = 2 mm, polydispersity p) in a 2 cm box, overlaps allowed, then
    // extra ones on exact cell edges: the list equals brute force exactly, and the wall contacts
    // counted by contactStatistics equal brute force.
    const double polydispersity = GetParam();
    const double meanRadius = 1e-3, length = 0.02;
    RandomGenerator random(17);
    SpeciesHandler species;
    const SpeciesIndex s = species.add({"grain", 2500.0, elasticLaw()});
    ParticleHandler p;
    WallHandler walls;
    addBox(walls, s, length);

    auto randomRadius = [&] {
        return meanRadius * random.uniform(1.0 - polydispersity, 1.0 + polydispersity);
    };
    const double maxRadius = meanRadius * (1.0 + polydispersity);
    // A particle of the largest radius at two opposite corners fixes the bounding box and the
    // largest diameter, so the cell size is known before the remaining particles are placed.
    p.add(Vec3(0, 0, 0), maxRadius, s, 2500.0);
    p.add(Vec3(length, length, length), maxRadius, s, 2500.0);
    for (int n = 0; n < 400; ++n) {
        p.add(Vec3(random.uniform(0, length), random.uniform(0, length), random.uniform(0, length)),
              randomRadius(), s, 2500.0);
    }
    // Particles on the faces of the bounding box (and overlapping the walls there).
    for (int n = 0; n < 30; ++n) {
        Vec3 x(random.uniform(0, length), random.uniform(0, length), random.uniform(0, length));
        x[n % 3] = (n % 2 == 0) ? 0.0 : length;
        p.add(x, randomRadius(), s, 2500.0);
    }

    // Particles on cell edges. The handler builds its grid with cell size >= largest diameter + skin
    // over the particles' bounding box; a grid built the same way gives the edges. The edge
    // particles are added with positions inside the bounding box and radii <= maxRadius, and the
    // grid is rebuilt with the final particle count, so the handler's grid is the same.
    const double skin = 0.25 * meanRadius;
    const std::size_t edgeGroups = 40, perGroup = 4;
    const std::size_t total = p.size() + edgeGroups * perGroup;
    std::vector<Vec3> layout(p.position.begin(), p.position.end());
    layout.resize(total, Vec3::Constant(0.5 * length));
    LinkedCellGrid grid;
    grid.build(layout, 2.0 * maxRadius + skin);
    const double cell = grid.cellSize();
    const double reach = 2.0 * maxRadius + skin; // two largest spheres
    const int cellsPerSide = static_cast<int>(std::floor(length / cell));
    ASSERT_GE(cellsPerSide, 3);
    for (std::size_t group = 0; group < edgeGroups; ++group) {
        const int axis = static_cast<int>(group % 3);
        const int k = 1 + static_cast<int>(group / 3) % (cellsPerSide - 1);
        const int ulps = static_cast<int>(group % 5) - 2; // -2 .. +2 ulps off the edge
        Vec3 a(random.uniform(0.2, 0.8) * length, random.uniform(0.2, 0.8) * length,
               random.uniform(0.2, 0.8) * length);
        a[axis] = k * cell;
        for (int u = 0; u < std::abs(ulps); ++u) {
            a[axis] = std::nextafter(a[axis], ulps > 0 ? 1.0 : -1.0);
        }
        // Partners of the largest radius at just under the reach on both sides along the axis, and
        // a touching one.
        Vec3 below = a, above = a, touching = a;
        below[axis] -= reach * (1.0 - 4.0 * std::numeric_limits<double>::epsilon());
        above[axis] += reach * (1.0 - 1e-9);
        touching[axis] += 2.0 * maxRadius * (1.0 - 1e-6);
        p.add(a, maxRadius, s, 2500.0);
        p.add(below, maxRadius, s, 2500.0);
        p.add(above, maxRadius, s, 2500.0);
        p.add(touching, maxRadius, s, 2500.0);
    }
    ASSERT_EQ(p.size(), total);

    InteractionHandler handler;
    handler.setSkin(skin);
    handler.rebuild(p, walls);
    LinkedCellGrid check;
    check.build(p.position, 2.0 * maxRadius + skin);
    ASSERT_EQ(check.cellSize(), cell) << "the edge particles were placed on the handler's grid";

    expectListMatchesBruteForce(handler, p, true);
    const auto stats = handler.statistics(p, walls, species);
    EXPECT_EQ(stats.particleContacts, bruteForcePairs(p, 0.0).size());
    EXPECT_EQ(stats.wallContacts, bruteForceWallContacts(p, walls));
    EXPECT_GT(stats.wallContacts, 30u);
    std::printf(
        "[ measured ] p = %.2f: %zu particles, %zu listed pairs, %zu contacts, %zu wall contacts, cell "
        "%.4g m\n",
        polydispersity, p.size(), handler.pairList().size(), stats.particleContacts, stats.wallContacts,
        cell);

    // The default skin (0.1 largest diameter) gives the same agreement.
    InteractionHandler defaults;
    defaults.rebuild(p, walls);
    EXPECT_DOUBLE_EQ(defaults.skin(), 0.2 * maxRadius);
    expectListMatchesBruteForce(defaults, p, true);
}

TEST_P(NeighbourSearchTest, ListsStayCompleteWhileParticlesMove) {
    // 300 elastic spheres with random velocities in a closed box, no gravity, 3000 steps: at every
    // step each touching pair is in the list and the contact counts (pairs and walls) equal brute
    // force; after each of the (at least 5) rebuilds the list equals brute force exactly.
    const double polydispersity = GetParam();
    const double meanRadius = 1e-3, length = 0.02;
    DPMBase sim;
    const SpeciesIndex s = sim.species().add({"grain", 2500.0, elasticLaw()});
    addBox(sim.walls(), s, length);
    for (int n = 0; n < 300; ++n) {
        const double r = meanRadius * sim.random().uniform(1.0 - polydispersity, 1.0 + polydispersity);
        // Random positions; only pairs overlapping by more than 5 % of a diameter are refused.
        Vec3 x;
        bool free = false;
        while (!free) {
            x = Vec3(sim.random().uniform(r, length - r), sim.random().uniform(r, length - r),
                     sim.random().uniform(r, length - r));
            free = true;
            for (std::size_t j = 0; j < sim.particles().size() && free; ++j) {
                free = (x - sim.particles().position[j]).norm() > 0.95 * (r + sim.particles().radius[j]);
            }
        }
        const Vec3 v(sim.random().uniform(-0.3, 0.3), sim.random().uniform(-0.3, 0.3),
                     sim.random().uniform(-0.3, 0.3));
        sim.particles().add(x, r, s, 2500.0, v);
    }
    sim.setGravity(Vec3::Zero());
    sim.initialize();
    expectListMatchesBruteForce(sim.interactions(), sim.particles(), true);

    std::size_t rebuilds = sim.interactions().rebuildCount();
    std::size_t contactSum = 0, wallContactSum = 0;
    for (int step = 0; step < 3000 && !HasFailure(); ++step) {
        sim.timeStep();
        const bool rebuilt = sim.interactions().rebuildCount() != rebuilds;
        rebuilds = sim.interactions().rebuildCount();
        expectListMatchesBruteForce(sim.interactions(), sim.particles(), rebuilt);
        const auto stats = sim.contactStatistics();
        EXPECT_EQ(stats.particleContacts, bruteForcePairs(sim.particles(), 0.0).size());
        EXPECT_EQ(stats.wallContacts, bruteForceWallContacts(sim.particles(), sim.walls()));
        contactSum += stats.particleContacts;
        wallContactSum += stats.wallContacts;
    }
    const std::size_t rebuildsDuringRun = sim.interactions().rebuildCount() - 1;
    std::printf("[ measured ] p = %.2f: %zu rebuilds in 3000 steps, %zu pair and %zu wall contact-steps\n",
                polydispersity, rebuildsDuringRun, contactSum, wallContactSum);
    EXPECT_GE(rebuildsDuringRun, 5u);
    EXPECT_GT(contactSum, 1000u);
    EXPECT_GT(wallContactSum, 100u);
}

INSTANTIATE_TEST_SUITE_P(NeighbourSearch, NeighbourSearchTest, ::testing::Values(0.0, 0.05, 0.5),
                         polydispersityName);

TEST(LinkedCellOrder, TheLongestAxisIsNumberedSlowestAndNeighboursAreStillFound) {
    // Boxes 24 cells long along x, y or z and 3 across: the cells are numbered with the long axis
    // slowest, so particlesByCell walks the long axis in order; and forEachNearby still visits
    // every particle closer than a cell (brute force), whatever axis is slowest.
    RandomGenerator random(7);
    const double cell = 1.0;
    for (int longAxis = 0; longAxis < 3; ++longAxis) {
        std::vector<Vec3> positions;
        for (int k = 0; k < 600; ++k) {
            Vec3 x(random.uniform(0.0, 3.0), random.uniform(0.0, 3.0), random.uniform(0.0, 3.0));
            x[longAxis] = random.uniform(0.0, 24.0);
            positions.push_back(x);
        }
        LinkedCellGrid grid;
        grid.build(positions, cell);
        const auto& order = grid.particlesByCell();
        ASSERT_EQ(order.size(), positions.size());
        for (std::size_t k = 1; k < order.size(); ++k) {
            EXPECT_LE(grid.cellOf(positions[order[k - 1]])[static_cast<std::size_t>(longAxis)],
                      grid.cellOf(positions[order[k]])[static_cast<std::size_t>(longAxis)])
                << "long axis " << longAxis << ", place " << k;
        }
        for (std::size_t i = 0; i < positions.size(); ++i) {
            std::set<std::uint32_t> found;
            grid.forEachNearby(positions[i], [&](std::uint32_t j) { found.insert(j); });
            for (std::size_t j = 0; j < positions.size(); ++j) {
                if ((positions[i] - positions[j]).norm() < grid.cellSize()) {
                    EXPECT_TRUE(found.count(static_cast<std::uint32_t>(j)))
                        << "long axis " << longAxis << ": " << j << " not near " << i;
                }
            }
        }
    }
}
