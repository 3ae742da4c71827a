// CG output (Kernel/CG/CGOutput.h): the CSV has one row per grid point with the resolved
// coordinates and every field, and the VTK image data file reads back with the grid's shape and
// the same values.

#include "CG/CGOutput.h"
#include "CG/CoarseGraining.h"

#include <gtest/gtest.h>

#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkXMLImageDataReader.h>

#include <filesystem>
#include <fstream>
#include <sstream>

using namespace janssen;

namespace {

CGFieldGrid sliceOfTwoGrains() {
    ParticleHandler particles;
    particles.add(Vec3(0.01, 0.01, 0.01), 2.5e-3, 0, 2500.0, Vec3(0.1, 0.0, 0.0));
    particles.add(Vec3(0.015, 0.01, 0.02), 2.5e-3, 0, 2500.0, Vec3(0.0, 0.0, -0.2));
    const AxisAlignedBox box{Vec3::Zero(), Vec3(0.025, 0.02, 0.03)};
    const CoarseGraining cg(CGGrid(CGCoordinates::XZ, box, {5, 1, 6}), GaussianFunction(2.5e-3));
    return cg.evaluateParticles(0.25, particles);
}

std::string temporaryPath(const std::string& name) {
    return (std::filesystem::temp_directory_path() / ("janssen_cg_output_" + name)).string();
}

} // namespace

TEST(CGOutput, CsvHasAHeaderAndOneRowPerPoint) {
    const CGFieldGrid fields = sliceOfTwoGrains();
    const std::string path = temporaryPath("slice.csv");
    writeCsv(fields, path);
    std::ifstream file(path);
    std::string line;
    std::string header;
    std::size_t rows = 0;
    std::string firstRow;
    while (std::getline(file, line)) {
        if (line.empty() || line[0] == '#') {
            continue;
        }
        if (header.empty()) {
            header = line;
        } else {
            rows += 1;
            if (firstRow.empty()) {
                firstRow = line;
            }
        }
    }
    EXPECT_EQ(rows, fields.size());
    EXPECT_EQ(header.rfind("x,z,density,volumeFraction,momentum_x", 0), 0u) << header;
    EXPECT_NE(header.find("stress_zz"), std::string::npos);
    // The first row starts with the first point's coordinates and density.
    std::istringstream values(firstRow);
    double x = 0.0, z = 0.0, density = 0.0;
    char comma = 0;
    values >> x >> comma >> z >> comma >> density;
    EXPECT_DOUBLE_EQ(x, fields.grid.point(0).x());
    EXPECT_DOUBLE_EQ(z, fields.grid.point(0).z());
    EXPECT_DOUBLE_EQ(density, fields[0].density);
    std::filesystem::remove(path);
}

TEST(CGOutput, VtkImageDataReadsBackWithTheGridsShapeAndValues) {
    const CGFieldGrid fields = sliceOfTwoGrains();
    const std::string path = temporaryPath("slice.vti");
    writeVtkImage(fields, path);
    vtkNew<vtkXMLImageDataReader> reader;
    reader->SetFileName(path.c_str());
    reader->Update();
    vtkImageData* image = reader->GetOutput();
    int dimensions[3];
    image->GetDimensions(dimensions);
    EXPECT_EQ(dimensions[0], 5);
    EXPECT_EQ(dimensions[1], 1);
    EXPECT_EQ(dimensions[2], 6);
    vtkDataArray* density = image->GetPointData()->GetArray("density");
    vtkDataArray* stress = image->GetPointData()->GetArray("stress");
    ASSERT_NE(density, nullptr);
    ASSERT_NE(stress, nullptr);
    EXPECT_EQ(stress->GetNumberOfComponents(), 9);
    for (std::size_t i = 0; i < fields.size(); ++i) {
        EXPECT_DOUBLE_EQ(density->GetComponent(static_cast<vtkIdType>(i), 0), fields[i].density);
    }
    // The image's point positions are the CG points.
    double where[3];
    image->GetPoint(static_cast<vtkIdType>(fields.grid.index(3, 0, 4)), where);
    const Vec3 expected = fields.grid.point(fields.grid.index(3, 0, 4));
    EXPECT_NEAR(where[0], expected.x(), 1e-12);
    EXPECT_NEAR(where[2], expected.z(), 1e-12);
    std::filesystem::remove(path);
}

TEST(CGOutput, UnwritablePathIsAnError) {
    const CGFieldGrid fields = sliceOfTwoGrains();
    EXPECT_THROW(writeCsv(fields, "/nonexistent-directory/x.csv"), std::runtime_error);
}
