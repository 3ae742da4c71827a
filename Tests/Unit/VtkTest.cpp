// VTK output, read back with VTK's own XML reader: the particles' points and arrays, the walls as
// polygons clipped to a box, and the .pvd collection that lists every frame.

#include "IO/VtkWriter.h"
#include "IO/WallPolygon.h"
#include "IoTestSupport.h"

#include <gtest/gtest.h>

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkStringArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>

using namespace janssen;
using janssen::testing::runAsProgram;
using janssen::testing::TemporaryDirectory;
using janssen::testing::TinyScene;

namespace {

vtkNew<vtkXMLUnstructuredGridReader> readVtu(const std::string& path) {
    vtkNew<vtkXMLUnstructuredGridReader> reader;
    reader->SetFileName(path.c_str());
    reader->Update();
    return reader;
}

ParticleHandler threeParticles() {
    ParticleHandler particles;
    particles.add(Vec3(0.0, 0.0, 0.0), 1e-3, 0, 2500.0, Vec3(1, 2, 3), Vec3(4, 5, 6));
    particles.add(Vec3(0.01, 0.0, 0.0), 2e-3, 1, 2500.0, Vec3(-1, 0, 0));
    particles.add(Vec3(0.0, 0.02, 0.03), 1.5e-3, 0, 2500.0);
    particles.force[1] = Vec3(0.5, -0.25, 9.81);
    return particles;
}

Vec3 tupleOf(vtkDataArray* array, vtkIdType i) {
    double value[3];
    array->GetTuple(i, value);
    return Vec3(value[0], value[1], value[2]);
}

AxisAlignedBox unitBox() {
    return {Vec3::Zero(), Vec3::Ones()};
}

/// A polygon's normal from its corners (Newell's method), normalised.
Vec3 polygonNormal(const std::vector<Vec3>& corners) {
    Vec3 sum = Vec3::Zero();
    for (std::size_t i = 0; i < corners.size(); ++i) {
        sum += corners[i].cross(corners[(i + 1) % corners.size()]);
    }
    return sum.normalized();
}

} // namespace

TEST(Vtk, ParticlesReadBackWithTheirPointsAndArrays) {
    const TemporaryDirectory directory;
    ParticleHandler particles = threeParticles();
    particles.permute({1, 2, 0}); // the ids no longer follow the index
    for (const bool compress : {false, true}) {
        const std::string path = directory / (compress ? "compressed.vtu" : "plain.vtu");
        writeParticlesVtu(path, particles, compress);
        EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
        auto reader = readVtu(path);
        vtkUnstructuredGrid* grid = reader->GetOutput();
        ASSERT_EQ(grid->GetNumberOfPoints(), 3);
        ASSERT_EQ(grid->GetNumberOfCells(), 3);
        EXPECT_EQ(grid->GetCellType(2), VTK_VERTEX);
        vtkPointData* data = grid->GetPointData();
        for (vtkIdType i = 0; i < 3; ++i) {
            const auto p = static_cast<std::size_t>(i);
            double point[3];
            grid->GetPoint(i, point);
            EXPECT_EQ(Vec3(point[0], point[1], point[2]), particles.position[p]);
            EXPECT_EQ(data->GetArray("radius")->GetTuple1(i), particles.radius[p]);
            EXPECT_EQ(data->GetArray("species")->GetTuple1(i), static_cast<double>(particles.species[p]));
            ASSERT_NE(data->GetGlobalIds(), nullptr);
            EXPECT_EQ(data->GetGlobalIds()->GetTuple1(i), static_cast<double>(particles.id[p]));
            EXPECT_EQ(tupleOf(data->GetArray("velocity"), i), particles.velocity[p]);
            EXPECT_EQ(tupleOf(data->GetArray("angular_velocity"), i), particles.angularVelocity[p]);
            EXPECT_EQ(tupleOf(data->GetArray("force"), i), particles.force[p]);
        }
    }
    // The zeros in the arrays compress well.
    EXPECT_LT(std::filesystem::file_size(directory / "compressed.vtu"),
              std::filesystem::file_size(directory / "plain.vtu"));
}

TEST(Vtk, NoParticlesIsAnEmptyButValidFile) {
    const TemporaryDirectory directory;
    writeParticlesVtu(directory / "empty.vtu", ParticleHandler(), true);
    auto reader = readVtu(directory / "empty.vtu");
    EXPECT_EQ(reader->GetOutput()->GetNumberOfPoints(), 0);
}

TEST(Vtk, APlaneClippedToABoxIsAConvexPolygonInThePlane) {
    // A face of the box: a square.
    auto corners = planeBoxPolygon(Vec3(0, 0, -1), Vec3(0, 0, 0), unitBox());
    ASSERT_EQ(corners.size(), 4u);
    EXPECT_NEAR((polygonNormal(corners) - Vec3(0, 0, -1)).norm(), 0.0, 1e-12);
    // Through the middle, across a corner, and on the diagonal: 4, 3 and 6 corners.
    EXPECT_EQ(planeBoxPolygon(Vec3(1, 0, 0), Vec3(0.5, 0, 0), unitBox()).size(), 4u);
    EXPECT_EQ(planeBoxPolygon(Vec3(1, 1, 1), Vec3(0.2, 0, 0), unitBox()).size(), 3u);
    corners = planeBoxPolygon(Vec3(1, 1, 1), Vec3(0.5, 0.5, 0.5), unitBox());
    ASSERT_EQ(corners.size(), 6u);
    for (const auto& corner : corners) {
        EXPECT_NEAR(Vec3(1, 1, 1).normalized().dot(corner - Vec3(0.5, 0.5, 0.5)), 0.0, 1e-12);
        EXPECT_TRUE(unitBox().shrunk(-1e-12).contains(corner));
    }
    // Counter-clockwise around the normal, so the polygon's own normal is the wall's.
    EXPECT_NEAR((polygonNormal(corners) - Vec3(1, 1, 1).normalized()).norm(), 0.0, 1e-12);
    // Missing the box, or touching only an edge, is nothing to draw.
    EXPECT_TRUE(planeBoxPolygon(Vec3(0, 0, 1), Vec3(0, 0, 2), unitBox()).empty());
    EXPECT_TRUE(planeBoxPolygon(Vec3(1, 1, 0), Vec3(0, 0, 0), unitBox()).empty());
}

TEST(Vtk, WallsReadBackAsPolygonsWithTheirArrays) {
    const TemporaryDirectory directory;
    WallHandler walls;
    walls.emplace<InfiniteWall>("base", 0, Vec3(0, 0, -1), Vec3(0, 0, 0));
    walls.emplace<InfiniteWall>("far_away", 0, Vec3(0, 0, 1), Vec3(0, 0, 5));
    walls.emplace<InfiniteWall>("diagonal", 0, Vec3(1, 1, 1), Vec3(0.5, 0.5, 0.5));
    walls[2].setConstantVelocity(Vec3(0.1, 0.2, 0.3));
    walls[0].addForce(Vec3(0, 0, -2.5), Vec3::Zero());
    writeWallsVtu(directory / "walls.vtu", walls, unitBox(), true);

    auto reader = readVtu(directory / "walls.vtu");
    vtkUnstructuredGrid* grid = reader->GetOutput();
    ASSERT_EQ(grid->GetNumberOfCells(), 2); // the wall far away misses the box
    EXPECT_EQ(grid->GetCellType(0), VTK_POLYGON);
    EXPECT_EQ(grid->GetCell(0)->GetNumberOfPoints(), 4);
    EXPECT_EQ(grid->GetCell(1)->GetNumberOfPoints(), 6);
    EXPECT_EQ(grid->GetNumberOfPoints(), 10);
    vtkCellData* data = grid->GetCellData();
    EXPECT_EQ(data->GetArray("wall_index")->GetTuple1(0), 0.0);
    EXPECT_EQ(data->GetArray("wall_index")->GetTuple1(1), 2.0);
    EXPECT_EQ(tupleOf(data->GetArray("force"), 0), Vec3(0, 0, -2.5));
    EXPECT_EQ(tupleOf(data->GetArray("velocity"), 1), Vec3(0.1, 0.2, 0.3));
    EXPECT_EQ(tupleOf(data->GetArray("normal"), 0), Vec3(0, 0, -1));
    auto* names = vtkStringArray::SafeDownCast(grid->GetFieldData()->GetAbstractArray("wall_name"));
    ASSERT_NE(names, nullptr);
    ASSERT_EQ(names->GetNumberOfValues(), 3);
    EXPECT_EQ(names->GetValue(1), "far_away");
    for (vtkIdType i = 0; i < grid->GetNumberOfPoints(); ++i) {
        double point[3];
        grid->GetPoint(i, point);
        EXPECT_TRUE(unitBox().shrunk(-1e-12).contains(Vec3(point[0], point[1], point[2])));
    }
}

TEST(Vtk, AnUnwritablePathIsAOneLineError) {
    try {
        writeParticlesVtu("/nonexistent-directory/particles.vtu", threeParticles(), false);
        FAIL() << "no error";
    } catch (const std::runtime_error& error) {
        const std::string message = error.what();
        EXPECT_NE(message.find("/nonexistent-directory/particles.vtu"), std::string::npos) << message;
        EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
}

TEST(Vtk, ThePvdListsEveryFrameWithItsTime) {
    const TemporaryDirectory directory;
    const ParticleHandler particles = threeParticles();
    WallHandler walls;
    walls.emplace<InfiniteWall>("base", 0, Vec3(0, 0, -1), Vec3(0, 0, 0));
    VtkTimeSeries series(directory.path(), "run", true);
    for (int k = 0; k < 3; ++k) {
        series.writeFrame(0.25 * k, particles, walls, unitBox());
    }
    const auto dataSets = readPvd(series.pvdPath());
    ASSERT_EQ(dataSets.size(), 6u);
    for (int k = 0; k < 3; ++k) {
        const PvdDataSet& particleSet = dataSets[static_cast<std::size_t>(2 * k)];
        const PvdDataSet& wallSet = dataSets[static_cast<std::size_t>(2 * k + 1)];
        EXPECT_EQ(particleSet.time, 0.25 * k);
        EXPECT_EQ(particleSet.file, "run_particles_" + std::to_string(k) + ".vtu");
        EXPECT_EQ(particleSet.part, 0);
        EXPECT_EQ(wallSet.time, 0.25 * k);
        EXPECT_EQ(wallSet.file, "run_walls_" + std::to_string(k) + ".vtu");
        EXPECT_EQ(wallSet.part, 1);
        EXPECT_TRUE(std::filesystem::exists(directory.path() / particleSet.file));
        EXPECT_TRUE(std::filesystem::exists(directory.path() / wallSet.file));
    }
    // A restarted run keeps the frames up to its start and numbers its own after them.
    VtkTimeSeries resumed(directory.path(), "run", true, 0.3);
    resumed.writeFrame(0.5, particles, walls, unitBox());
    const auto afterRestart = readPvd(series.pvdPath());
    ASSERT_EQ(afterRestart.size(), 6u);
    EXPECT_EQ(afterRestart[4].time, 0.5);
    EXPECT_EQ(afterRestart[4].file, "run_particles_2.vtu");
}

TEST(Vtk, ARunWritesAFrameEveryIntervalListedInItsPvd) {
    const TemporaryDirectory directory;
    TinyScene scene; // 10 ms; a frame every 2 ms, and one at the start: 6 frames
    std::string errors;
    ASSERT_EQ(runAsProgram(scene,
                           {"--output", directory.path().string(), "--set", "output.vtk_interval=0.002"},
                           &errors),
              0)
        << errors;
    const auto dataSets = readPvd(directory.path() / "tiny.pvd");
    ASSERT_EQ(dataSets.size(), 12u);
    EXPECT_EQ(dataSets.front().time, 0.0);
    EXPECT_NEAR(dataSets.back().time, 0.01, 1e-12);
    auto reader = readVtu((directory.path() / dataSets.back().file).string());
    EXPECT_EQ(reader->GetOutput()->GetNumberOfCells(), 1); // the floor, clipped to the scene's domain
    auto particlesReader = readVtu((directory.path() / dataSets[10].file).string());
    ASSERT_EQ(particlesReader->GetOutput()->GetNumberOfPoints(), 2);
    double point[3];
    particlesReader->GetOutput()->GetPoint(1, point);
    EXPECT_EQ(point[2], scene.particles().position[1].z());
}
