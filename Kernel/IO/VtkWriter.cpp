#include "IO/VtkWriter.h"

#include "IO/AtomicFile.h"
#include "IO/WallPolygon.h"

#include <boost/property_tree/ptree.hpp>
#include <boost/property_tree/xml_parser.hpp>

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCommand.h>
#include <vtkDoubleArray.h>
#include <vtkExecutive.h>
#include <vtkFieldData.h>
#include <vtkIdTypeArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkStringArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridWriter.h>
#include <vtkZLibDataCompressor.h>

#include <array>
#include <charconv>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace janssen {

namespace {

/// Catches VTK's error messages, which it would otherwise print over several lines, so that the
/// failure can be reported as one line.
class VtkErrorCatcher : public vtkCommand {
public:
    static VtkErrorCatcher* New() { return new VtkErrorCatcher; }
    void Execute(vtkObject*, unsigned long, void* callData) override {
        if (message.empty() && callData != nullptr) {
            message = static_cast<const char*>(callData);
            for (char& c : message) {
                c = c == '\n' ? ' ' : c;
            }
        }
    }
    std::string message;
};

/// A VTK array of three components from an array of Vec3 (anything with size() and operator[]).
template <class Vec3Array>
vtkNew<vtkDoubleArray> vectorArray(const char* name, const Vec3Array& values) {
    vtkNew<vtkDoubleArray> array;
    array->SetName(name);
    array->SetNumberOfComponents(3);
    array->SetNumberOfTuples(static_cast<vtkIdType>(values.size()));
    for (std::size_t i = 0; i < values.size(); ++i) {
        array->SetTypedTuple(static_cast<vtkIdType>(i), values[i].data());
    }
    return array;
}

void write(const std::string& path, vtkUnstructuredGrid* grid, bool compress) {
    const std::filesystem::path temporary = temporaryPathFor(path);
    if (!std::ofstream(temporary)) { // say so plainly, before VTK reports it over many lines
        throw std::runtime_error("cannot write VTK file '" + path + "': cannot create '" +
                                 temporary.string() + "'");
    }
    vtkNew<vtkXMLUnstructuredGridWriter> writer;
    vtkNew<VtkErrorCatcher> errors;
    writer->AddObserver(vtkCommand::ErrorEvent, errors);
    writer->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, errors);
    writer->SetFileName(temporary.c_str());
    writer->SetInputData(grid);
    writer->SetDataModeToAppended();
    writer->EncodeAppendedDataOff(); // raw binary, not base64
    if (compress) {
        vtkNew<vtkZLibDataCompressor> compressor;
        writer->SetCompressor(compressor);
    } else {
        writer->SetCompressor(nullptr);
    }
    if (writer->Write() != 1 || !errors->message.empty()) {
        throw std::runtime_error("cannot write VTK file '" + path + "'" +
                                 (errors->message.empty() ? "" : ": " + errors->message));
    }
    replaceFile(temporary, path);
}

std::string shortest(double value) {
    std::array<char, 32> buffer{};
    const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
    return std::string(buffer.data(), result.ptr);
}

} // namespace

void writeParticlesVtu(const std::string& path, const ParticleHandler& particles, bool compress) {
    const auto count = static_cast<vtkIdType>(particles.size());
    vtkNew<vtkPoints> points;
    points->SetDataTypeToDouble();
    points->SetNumberOfPoints(count);
    for (vtkIdType i = 0; i < count; ++i) {
        points->SetPoint(i, particles.position[static_cast<std::size_t>(i)].data());
    }
    // Vertex cell i is point i: offsets 0..N, connectivity 0..N-1.
    vtkNew<vtkIdTypeArray> offsets;
    vtkNew<vtkIdTypeArray> connectivity;
    offsets->SetNumberOfValues(count + 1);
    connectivity->SetNumberOfValues(count);
    for (vtkIdType i = 0; i <= count; ++i) {
        offsets->SetValue(i, i);
        if (i < count) {
            connectivity->SetValue(i, i);
        }
    }
    vtkNew<vtkCellArray> cells;
    cells->SetData(offsets, connectivity);

    vtkNew<vtkUnstructuredGrid> grid;
    grid->SetPoints(points);
    grid->SetCells(VTK_VERTEX, cells);

    vtkNew<vtkDoubleArray> radius;
    radius->SetName("radius");
    vtkNew<vtkIntArray> species;
    species->SetName("species");
    // The persistent id, as VTK's global ids: ParaView follows particles by it (Temporal Particles
    // To Pathlines) whatever order a frame lists them in.
    vtkNew<vtkIdTypeArray> id;
    id->SetName("id");
    radius->SetNumberOfValues(count);
    species->SetNumberOfValues(count);
    id->SetNumberOfValues(count);
    for (vtkIdType i = 0; i < count; ++i) {
        radius->SetValue(i, particles.radius[static_cast<std::size_t>(i)]);
        species->SetValue(i, static_cast<int>(particles.species[static_cast<std::size_t>(i)]));
        id->SetValue(i, static_cast<vtkIdType>(particles.id[static_cast<std::size_t>(i)]));
    }
    vtkPointData* data = grid->GetPointData();
    data->AddArray(radius);
    data->AddArray(vectorArray("velocity", particles.velocity));
    data->AddArray(vectorArray("angular_velocity", particles.angularVelocity));
    data->AddArray(vectorArray("force", particles.force));
    data->AddArray(species);
    data->SetGlobalIds(id);
    data->SetActiveScalars("radius");
    data->SetActiveVectors("velocity");
    write(path, grid, compress);
}

void writeWallsVtu(const std::string& path, const WallHandler& walls, const AxisAlignedBox& clipBox,
                   bool compress) {
    vtkNew<vtkPoints> points;
    points->SetDataTypeToDouble();
    vtkNew<vtkCellArray> cells;
    vtkNew<vtkIntArray> index;
    index->SetName("wall_index");
    std::vector<Vec3> normals, velocities, forces;
    vtkNew<vtkStringArray> names;
    names->SetName("wall_name");
    for (std::size_t w = 0; w < walls.size(); ++w) {
        names->InsertNextValue(walls[w].name());
        const std::vector<Vec3> corners =
            clipBox.isEmpty() ? std::vector<Vec3>{}
                              : planeBoxPolygon(walls[w].normal(), walls[w].origin(), clipBox);
        if (corners.empty()) {
            continue;
        }
        std::vector<vtkIdType> cornerIds;
        for (const auto& corner : corners) {
            cornerIds.push_back(points->InsertNextPoint(corner.data()));
        }
        cells->InsertNextCell(static_cast<vtkIdType>(cornerIds.size()), cornerIds.data());
        index->InsertNextValue(static_cast<int>(w));
        normals.push_back(walls[w].normal());
        velocities.push_back(walls[w].velocity());
        forces.push_back(walls[w].force());
    }
    vtkNew<vtkUnstructuredGrid> grid;
    grid->SetPoints(points);
    grid->SetCells(VTK_POLYGON, cells);
    vtkCellData* data = grid->GetCellData();
    data->AddArray(index);
    data->AddArray(vectorArray("normal", normals));
    data->AddArray(vectorArray("velocity", velocities));
    data->AddArray(vectorArray("force", forces));
    grid->GetFieldData()->AddArray(names);
    write(path, grid, compress);
}

AxisAlignedBox paddedBoundingBox(const ParticleHandler& particles) {
    AxisAlignedBox box{Vec3::Constant(1.0), Vec3::Constant(-1.0)};
    if (particles.empty()) {
        return box;
    }
    box.min = box.max = particles.position[0];
    for (const auto& p : particles.position) {
        box.min = box.min.cwiseMin(p);
        box.max = box.max.cwiseMax(p);
    }
    return box.shrunk(-2.0 * particles.maxRadius());
}

void writePvd(const std::filesystem::path& path, const std::vector<PvdDataSet>& dataSets) {
    boost::property_tree::ptree document;
    auto& file = document.add("VTKFile", "");
    file.put("<xmlattr>.type", "Collection");
    file.put("<xmlattr>.version", "0.1");
    file.put("<xmlattr>.byte_order", "LittleEndian");
    auto& collection = file.add("Collection", "");
    for (const auto& dataSet : dataSets) {
        auto& entry = collection.add("DataSet", "");
        entry.put("<xmlattr>.timestep", shortest(dataSet.time));
        entry.put("<xmlattr>.group", "");
        entry.put("<xmlattr>.part", dataSet.part);
        entry.put("<xmlattr>.file", dataSet.file);
    }
    std::ostringstream text;
    boost::property_tree::write_xml(text, document,
                                    boost::property_tree::xml_writer_make_settings<std::string>(' ', 2));
    writeFileAtomically(path, text.str());
}

std::vector<PvdDataSet> readPvd(const std::filesystem::path& path) {
    boost::property_tree::ptree document;
    try {
        boost::property_tree::read_xml(path.string(), document);
        std::vector<PvdDataSet> dataSets;
        for (const auto& [tag, entry] : document.get_child("VTKFile.Collection")) {
            if (tag == "DataSet") {
                dataSets.push_back({entry.get<double>("<xmlattr>.timestep"),
                                    entry.get<int>("<xmlattr>.part", 0),
                                    entry.get<std::string>("<xmlattr>.file")});
            }
        }
        return dataSets;
    } catch (const boost::property_tree::ptree_error& error) {
        throw std::runtime_error("'" + path.string() + "' is not a readable VTK collection: " + error.what());
    }
}

VtkTimeSeries::VtkTimeSeries(std::filesystem::path directory, std::string name, bool compress,
                             std::optional<double> resumeAfterTime)
    : directory_(std::move(directory)), name_(std::move(name)), compress_(compress) {
    if (resumeAfterTime && std::filesystem::exists(pvdPath())) {
        for (const auto& dataSet : readPvd(pvdPath())) {
            if (dataSet.time <= *resumeAfterTime) {
                dataSets_.push_back(dataSet);
                frameCount_ += dataSet.part == 0 ? 1 : 0;
            }
        }
    }
}

void VtkTimeSeries::writeFrame(double time, const ParticleHandler& particles, const WallHandler& walls,
                               const AxisAlignedBox& clipBox) {
    const std::string k = std::to_string(frameCount_);
    const std::string particleFile = name_ + "_particles_" + k + ".vtu";
    const std::string wallFile = name_ + "_walls_" + k + ".vtu";
    writeParticlesVtu((directory_ / particleFile).string(), particles, compress_);
    writeWallsVtu((directory_ / wallFile).string(), walls, clipBox, compress_);
    dataSets_.push_back({time, 0, particleFile});
    dataSets_.push_back({time, 1, wallFile});
    ++frameCount_;
    writePvd(pvdPath(), dataSets_);
}

} // namespace janssen
