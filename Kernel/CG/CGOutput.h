#pragma once
/// \file CGOutput.h
/// Writes CG fields for plotting: CSV for profiles (pandas, gnuplot, spreadsheets) and VTK image data
/// for 2-D and 3-D grids, which ParaView opens on top of the particles.
///
/// Both files hold, per grid point: the resolved coordinates; density, volumeFraction; momentum,
/// velocity, interactionForceDensity (3 components); kineticStress, contactStress, stress (9
/// components, row-major xx xy xz yx ... zz). Stresses are compression-positive.

#include "CG/CGFieldGrid.h"

#include <string>

namespace janssen {

/// One row per grid point (x fastest), after '#' comment lines describing the grid, kernel and
/// time. Throws std::runtime_error if the file cannot be written.
void writeCsv(const CGFieldGrid& fields, const std::string& path);

/// A .vti file (vtkXMLImageDataWriter): the grid as image data whose points are the CG points (one
/// layer along averaged directions) with every field as point data, and the time as field data
/// "TimeValue". Throws std::runtime_error if the file cannot be written.
void writeVtkImage(const CGFieldGrid& fields, const std::string& path);

} // namespace janssen
