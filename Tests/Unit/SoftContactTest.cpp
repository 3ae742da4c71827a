// Contacts far too soft for their load: overlaps above 10 % of a diameter are warned about, with
// the largest overlap named; overlaps above half a diameter stop the run (exit code 3).

#include "DPMBase.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>

using namespace janssen;

namespace {
/// A column of `count` grains of 5 mm on a base, with contact time tc: the lowest contact carries
/// the whole column's weight, so its overlap grows like count x g tc^2 / pi^2.
class SoftColumn : public DPMBase {
public:
    SoftColumn(double contactTime, int count) : contactTime_(contactTime), count_(count) {}
    void setupInitialConditions() override {
        LinearViscoelasticFrictionLaw::Parameters law;
        law.contactTime = contactTime_;
        law.restitution = 0.5;
        law.slidingFriction = 0.0;
        const auto grain = species().add({"grain", 2500.0, LinearViscoelasticFrictionLaw(law)});
        walls().emplace<InfiniteWall>("base", grain, Vec3(0, 0, -1), Vec3(0, 0, 0));
        for (int k = 0; k < count_; ++k) {
            particles().add(Vec3(0, 0, 2.5e-3 + 5e-3 * k), 2.5e-3, grain, 2500.0);
        }
        setStabilityCheckInterval(10);
        setOutputDirectory(std::filesystem::temp_directory_path().string());
        setName("soft-column-test");
    }

private:
    double contactTime_;
    int count_;
};

/// The overlap named in the warning "warning: the largest overlap is <x> of a particle diameter",
/// or NaN if there is no such warning.
double warnedOverlap(const std::string& messages) {
    const std::string prefix = "warning: the largest overlap is ";
    const auto start = messages.find(prefix);
    if (start == std::string::npos) {
        return std::numeric_limits<double>::quiet_NaN();
    }
    return std::stod(messages.substr(start + prefix.size()));
}
} // namespace

TEST(SoftContacts, OverlapsAboveTenPercentOfADiameterAreWarnedAbout) {
    // 10 grains, tc = 0.02 s: the bottom overlap settles near 10 x 9.81 x 0.02^2 / (pi^2 + ln^2 0.5)
    // = 3.8 mm per 5 mm (m_ij = m/2 between grains, m at the base), far above 10 %.
    SoftColumn column(0.02, 10);
    column.setTimeMax(0.3);
    ::testing::internal::CaptureStderr();
    const int status = column.solve();
    const std::string messages = ::testing::internal::GetCapturedStderr();
    // The warning (not only the blow-up message) names the largest overlap, above 0.1 d.
    const double warned = warnedOverlap(messages);
    EXPECT_GT(warned, 0.1) << messages;
    EXPECT_EQ(status, 3) << "an overlap this large must also stop the run";
    EXPECT_NE(messages.find("runaway overlap"), std::string::npos) << messages;
}

TEST(SoftContacts, ModerateOverlapsRunWithoutWarning) {
    // 10 grains, tc = 1e-3 s: the largest overlap is about 1e-5 m, 0.2 % of a diameter.
    SoftColumn column(1e-3, 10);
    column.setTimeMax(0.1);
    ::testing::internal::CaptureStderr();
    EXPECT_EQ(column.solve(), 0);
    const std::string messages = ::testing::internal::GetCapturedStderr();
    EXPECT_EQ(messages.find("largest overlap"), std::string::npos) << messages;
    EXPECT_LT(column.contactStatistics().maxRelativeOverlap, 0.01);
}

TEST(SoftContacts, SomewhatSoftContactsWarnButRun) {
    // 10 grains, tc = 5e-3 s: the static springs alone give 4.7 % of d at the base (10 m g on
    // k = m (pi^2 + ln^2 0.5) / tc^2) and 8.5 % between the two lowest grains (9 m g on k(m/2));
    // measured at t = 0.3 s: 0.12 d, so the column still rings. Above 0.1 d: warned, not stopped.
    SoftColumn column(5e-3, 10);
    column.setTimeMax(0.3);
    ::testing::internal::CaptureStderr();
    const int status = column.solve();
    const std::string messages = ::testing::internal::GetCapturedStderr();
    const double largest = column.contactStatistics().maxRelativeOverlap;
    std::printf("[ measured ] largest overlap %.4f of d\n", largest);
    EXPECT_GT(largest, 0.1);
    // The warning names the largest overlap at the check that first saw it above 0.1 d.
    const double warned = warnedOverlap(messages);
    std::printf("[ measured ] warned overlap %.4f of d\n", warned);
    EXPECT_GT(warned, 0.1) << messages;
    EXPECT_LT(warned, 0.5) << messages;
    EXPECT_EQ(status, 0) << messages;
    EXPECT_LT(largest, 0.5);
}
