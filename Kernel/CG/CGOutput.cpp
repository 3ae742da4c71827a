#include "CG/CGOutput.h"

#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkXMLImageDataWriter.h>

#include <array>
#include <fstream>
#include <functional>
#include <limits>
#include <stdexcept>
#include <vector>

namespace janssen {

namespace {

constexpr std::array<const char*, 3> axisNames{"x", "y", "z"};

/// One output quantity: a name and how to read its components from the fields at a point.
struct Column {
    std::string name;
    int components;
    std::function<void(const CGFields&, double*)> read;
};

std::vector<Column> outputColumns() {
    auto vector = [](std::string name, std::function<Vec3(const CGFields&)> get) {
        return Column{std::move(name), 3, [get](const CGFields& f, double* out) {
                          const Vec3 v = get(f);
                          for (int a = 0; a < 3; ++a) {
                              out[a] = v[a];
                          }
                      }};
    };
    auto tensor = [](std::string name, std::function<Matrix3(const CGFields&)> get) {
        return Column{std::move(name), 9, [get](const CGFields& f, double* out) {
                          const Matrix3 m = get(f);
                          for (int a = 0; a < 3; ++a) {
                              for (int b = 0; b < 3; ++b) {
                                  out[3 * a + b] = m(a, b);
                              }
                          }
                      }};
    };
    return {
        Column{"density", 1, [](const CGFields& f, double* out) { out[0] = f.density; }},
        Column{"volumeFraction", 1, [](const CGFields& f, double* out) { out[0] = f.volumeFraction; }},
        vector("momentum", [](const CGFields& f) { return f.momentum; }),
        vector("velocity", [](const CGFields& f) { return f.velocity(); }),
        vector("interactionForceDensity", [](const CGFields& f) { return f.interactionForceDensity; }),
        tensor("kineticStress", [](const CGFields& f) { return f.kineticStress(); }),
        tensor("contactStress", [](const CGFields& f) { return f.contactStress; }),
        tensor("stress", [](const CGFields& f) { return f.stress(); }),
    };
}

std::string componentSuffix(int components, int c) {
    if (components == 3) {
        return std::string("_") + axisNames[static_cast<std::size_t>(c)];
    }
    if (components == 9) {
        return std::string("_") + axisNames[static_cast<std::size_t>(c / 3)] +
               axisNames[static_cast<std::size_t>(c % 3)];
    }
    return "";
}

} // namespace

void writeCsv(const CGFieldGrid& fields, const std::string& path) {
    std::ofstream file(path);
    if (!file) {
        throw std::runtime_error("CG output: cannot open " + path + " for writing");
    }
    const CGGrid& grid = fields.grid;
    const AxisAlignedBox& box = grid.domain();
    file.precision(std::numeric_limits<double>::max_digits10);
    file << "# JanssenDPM coarse-grained fields, coordinates " << coordinatesName(grid.coordinates())
         << " (averaged over the domain in the other directions)\n"
         << "# domain min " << box.min.transpose() << " max " << box.max.transpose() << " [m], points "
         << grid.counts()[0] << " x " << grid.counts()[1] << " x " << grid.counts()[2] << "\n"
         << "# kernel " << fields.function << "\n"
         << "# time " << fields.time << " s, " << fields.samples << " snapshot(s) from " << fields.firstTime
         << " to " << fields.lastTime << " s\n"
         << "# SI units; stresses compression-positive, tensor components ab = row a, column b\n";

    const std::vector<Column> columns = outputColumns();
    std::vector<std::string> header;
    for (int k = 0; k < 3; ++k) {
        if (grid.isResolved(k)) {
            header.emplace_back(axisNames[static_cast<std::size_t>(k)]);
        }
    }
    for (const Column& column : columns) {
        for (int c = 0; c < column.components; ++c) {
            header.push_back(column.name + componentSuffix(column.components, c));
        }
    }
    for (std::size_t h = 0; h < header.size(); ++h) {
        file << (h > 0 ? "," : "") << header[h];
    }
    file << "\n";

    std::array<double, 9> values{};
    for (std::size_t i = 0; i < fields.size(); ++i) {
        const Vec3 point = grid.point(i);
        bool first = true;
        auto write = [&](double value) {
            file << (first ? "" : ",") << value;
            first = false;
        };
        for (int k = 0; k < 3; ++k) {
            if (grid.isResolved(k)) {
                write(point[k]);
            }
        }
        for (const Column& column : columns) {
            column.read(fields[i], values.data());
            for (int c = 0; c < column.components; ++c) {
                write(values[static_cast<std::size_t>(c)]);
            }
        }
        file << "\n";
    }
    if (!file) {
        throw std::runtime_error("CG output: writing " + path + " failed");
    }
}

void writeVtkImage(const CGFieldGrid& fields, const std::string& path) {
    const CGGrid& grid = fields.grid;
    vtkNew<vtkImageData> image;
    image->SetDimensions(static_cast<int>(grid.counts()[0]), static_cast<int>(grid.counts()[1]),
                         static_cast<int>(grid.counts()[2]));
    const Vec3 origin = grid.point(0);
    image->SetOrigin(origin.x(), origin.y(), origin.z());
    image->SetSpacing(grid.spacing().x(), grid.spacing().y(), grid.spacing().z());

    const auto pointCount = static_cast<vtkIdType>(fields.size());
    std::array<double, 9> values{};
    for (const Column& column : outputColumns()) {
        vtkNew<vtkDoubleArray> array;
        array->SetName(column.name.c_str());
        array->SetNumberOfComponents(column.components);
        for (int c = 0; column.components > 1 && c < column.components; ++c) {
            array->SetComponentName(c, componentSuffix(column.components, c).substr(1).c_str());
        }
        array->SetNumberOfTuples(pointCount);
        for (vtkIdType i = 0; i < pointCount; ++i) {
            column.read(fields[static_cast<std::size_t>(i)], values.data());
            array->SetTuple(i, values.data());
        }
        image->GetPointData()->AddArray(array);
    }
    vtkNew<vtkDoubleArray> time;
    time->SetName("TimeValue");
    time->InsertNextValue(fields.time);
    image->GetFieldData()->AddArray(time);

    vtkNew<vtkXMLImageDataWriter> writer;
    writer->SetFileName(path.c_str());
    writer->SetInputData(image);
    if (writer->Write() != 1) {
        throw std::runtime_error("CG output: vtkXMLImageDataWriter could not write " + path);
    }
}

} // namespace janssen
