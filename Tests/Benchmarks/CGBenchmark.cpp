/// \file CGBenchmark.cpp
/// The cost of coarse-graining a settled bed of about 3000 grains (0.05 m x 0.05 m box, d = 5 mm),
/// and the cost of a time step with CG off, with a CG object that is never evaluated, and with a
/// Z profile every 100 steps. With CG off no CG code runs at all: the time loop (DPMBase) does not
/// know about CG, so "off" is the kernel exactly as it was before CG existed.
///
/// Prints medians of repeated timings (std::chrono::steady_clock). Usage: cgbenchmark [grains] (the target
/// name CMake derives from CGBenchmark).

#include "CG/CoarseGraining.h"
#include "CG/StressProfiles.h"
#include "DPMBase.h"
#include "Particles/RandomInsertion.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <optional>
#include <vector>

using namespace janssen;

namespace {

constexpr double width = 0.05;
constexpr double diameter = 5e-3;

class Bed : public DPMBase {
public:
    explicit Bed(std::size_t count) : count_(count) {}

    void setupInitialConditions() override {
        LinearViscoelasticFrictionLaw::Parameters law;
        law.contactTime = 1e-3;
        law.restitution = 0.5;
        law.slidingFriction = 0.5;
        const SpeciesIndex glass = species().add({"glass", 2500.0, LinearViscoelasticFrictionLaw(law)});
        const SpeciesIndex wall = species().add({"wall", 0.0, LinearViscoelasticFrictionLaw(law)});
        walls().emplace<InfiniteWall>("base", wall, Vec3(0, 0, -1), Vec3(0, 0, 0));
        walls().emplace<InfiniteWall>("left", wall, Vec3(-1, 0, 0), Vec3(0, 0, 0));
        walls().emplace<InfiniteWall>("right", wall, Vec3(1, 0, 0), Vec3(width, 0, 0));
        walls().emplace<InfiniteWall>("front", wall, Vec3(0, -1, 0), Vec3(0, 0, 0));
        walls().emplace<InfiniteWall>("back", wall, Vec3(0, 1, 0), Vec3(0, width, 0));
        RandomInsertionSettings insertion;
        insertion.count = count_;
        insertion.species = glass;
        // Solid volume / 0.25, so random insertion finds room.
        const double height = static_cast<double>(count_) * 6.55e-8 / 0.25 / (width * width);
        insertRandomSpheres(particles(), {Vec3::Zero(), Vec3(width, width, height)}, insertion, random());
        setTimeMax(0.6); // long enough to land and come nearly to rest
    }

    double top() const {
        double highest = 0.0;
        for (std::size_t i = 0; i < particles().size(); ++i) {
            highest = std::max(highest, particles().position[i].z() + particles().radius[i]);
        }
        return highest;
    }

    /// Set to evaluate a CG profile every `sampleEvery` steps (the driver pattern).
    std::optional<CoarseGraining> sampledProfile;
    std::size_t sampleEvery = 100;
    void actionsAfterTimeStep() override {
        if (sampledProfile && step() % sampleEvery == 0) {
            lastProfileDensity_ += sampledProfile->evaluate(*this)[0].density;
        }
    }

private:
    std::size_t count_;
    double lastProfileDensity_ = 0.0;
};

double seconds(const std::function<void()>& work) {
    const auto start = std::chrono::steady_clock::now();
    work();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

double median(std::vector<double> values) {
    std::sort(values.begin(), values.end());
    const std::size_t n = values.size();
    return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

double medianTime(int repetitions, const std::function<void()>& work) {
    std::vector<double> times;
    for (int r = 0; r < repetitions; ++r) {
        times.push_back(seconds(work));
    }
    return median(times);
}

} // namespace

int main(int argc, char** argv) {
    const std::size_t grains = argc > 1 ? std::strtoul(argv[1], nullptr, 10) : 3000;
    Bed bed(grains);
    const double settling = seconds([&] { bed.solve(); });
    const ContactStatistics contacts = bed.contactStatistics();
    std::printf("bed: %zu grains in a %.3f m x %.3f m box, height %.3f m, %zu pair + %zu wall contacts, "
                "kinetic energy %.2e J (settled for %.1f s of CPU)\n",
                bed.particles().size(), width, width, bed.top(), contacts.particleContacts,
                contacts.wallContacts, bed.particles().kineticEnergy(), settling);

    const double w = 0.5 * diameter;
    const AxisAlignedBox domain{Vec3::Zero(), Vec3(width, width, bed.top())};
    const CoarseGraining zProfile(CGGrid::withSpacing(CGCoordinates::Z, domain, 0.1 * w),
                                  GaussianFunction(w));
    const CoarseGraining zProfileLucy(CGGrid::withSpacing(CGCoordinates::Z, domain, 0.1 * w),
                                      LucyFunction(3.0 * w));
    const CoarseGraining grid3d(CGGrid::withSpacing(CGCoordinates::XYZ, domain, w), GaussianFunction(w));
    const CoarseGraining grid3dLucy(CGGrid::withSpacing(CGCoordinates::XYZ, domain, w),
                                    LucyFunction(3.0 * w));
    StressProfileSettings profileSettings;
    profileSettings.container = domain;
    profileSettings.points = zProfile.grid().size();
    profileSettings.function = GaussianFunction(w);
    profileSettings.bulkMargin = diameter;
    StressProfiles stressProfiles(profileSettings);

    std::printf("\none CG evaluation (median of repeated runs):\n");
    auto report = [&](const char* what, const CoarseGraining& cg, int repetitions) {
        const double t = medianTime(repetitions, [&] { (void)cg.evaluate(bed); });
        std::printf("  %-44s %6zu points  %8.2f ms\n", what, cg.grid().size(), 1e3 * t);
        return t;
    };
    const double zTime = report("Z profile, Gaussian w = d/2, spacing w/10", zProfile, 21);
    report("Z profile, Lucy c = 3w, spacing w/10", zProfileLucy, 21);
    report("XYZ grid, Gaussian w = d/2, spacing w", grid3d, 7);
    report("XYZ grid, Lucy c = 3w, spacing w", grid3dLucy, 7);
    const double profilesTime = medianTime(21, [&] { stressProfiles.sample(bed); });
    std::printf("  %-44s %6zu points  %8.2f ms\n", "StressProfiles::sample (2 Z profiles + walls)",
                zProfile.grid().size(), 1e3 * profilesTime);

    // Step costs. The three variants alternate, so that drifts of the shared machine hit all alike.
    const int stepsPerRun = 200;
    const int runs = 9;
    std::vector<double> off, idle, sampled;
    for (int r = 0; r < runs; ++r) {
        bed.sampledProfile.reset();
        off.push_back(seconds([&] {
            for (int s = 0; s < stepsPerRun; ++s) {
                bed.timeStep();
            }
        }));
        // A CG object exists (as a driver member would) but is never evaluated.
        const CoarseGraining unused(CGGrid::withSpacing(CGCoordinates::XYZ, domain, w), GaussianFunction(w));
        idle.push_back(seconds([&] {
            for (int s = 0; s < stepsPerRun; ++s) {
                bed.timeStep();
            }
        }));
        (void)unused.grid().size();
        bed.sampledProfile.emplace(zProfile);
        sampled.push_back(seconds([&] {
            for (int s = 0; s < stepsPerRun; ++s) {
                bed.timeStep();
            }
        }));
    }
    bed.sampledProfile.reset();
    const double perStepOff = median(off) / stepsPerRun;
    const double perStepIdle = median(idle) / stepsPerRun;
    const double perStepSampled = median(sampled) / stepsPerRun;
    std::printf("\ntime step (median of %d runs of %d steps, %zu grains):\n", runs, stepsPerRun,
                bed.particles().size());
    std::printf("  CG off (no CG object)                         %8.1f us/step  %6.2f M grain-steps/s\n",
                1e6 * perStepOff, 1e-6 * static_cast<double>(grains) / perStepOff);
    std::printf("  CG object built, never evaluated              %8.1f us/step  (ratio to off %.3f)\n",
                1e6 * perStepIdle, perStepIdle / perStepOff);
    std::printf("  Z profile every 100 steps                     %8.1f us/step  (ratio to off %.3f; expected "
                "1 + %.3f)\n",
                1e6 * perStepSampled, perStepSampled / perStepOff, zTime / 100.0 / perStepOff);
    return 0;
}
