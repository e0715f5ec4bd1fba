#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "bauvox/core/Mesh.hpp"
#include "bauvox/core/Progress.hpp"

namespace bauvox::importers {

/// One IfcBuildingStorey of a model.
struct IfcStorey {
    std::string name;
    std::string globalId;
    /// Elevation in metres (the storey's Elevation attribute); NaN when the file gives none.
    double elevation = 0.0;
};

/// A building model read from an IFC STEP file (IFC2X3 or IFC4), with what the file says about
/// itself beside the triangles.
struct IfcModel {
    /// Building coordinates (metres, Z up, the file's own world frame): one part per IfcProduct
    /// with triangles (IfcSpace rooms included, hidden); openings are already cut out.
    Mesh mesh;
    /// FILE_SCHEMA of the header: "IFC2X3" or "IFC4".
    std::string schema;
    /// The project's length unit as the file names it ("METRE", "MILLIMETRE", "FOOT").
    std::string lengthUnit;
    /// Metres per file length unit (0.001 for millimetres); every coordinate is already scaled.
    double metresPerUnit = 1.0;
    /// Every IfcBuildingStorey, lowest first.
    std::vector<IfcStorey> storeys;
    /// Products with a body representation that gave no triangles (geometry IFC++ cannot convert).
    std::size_t failedProducts = 0;
    /// The first messages IFC++ reported while reading and converting (at most 20), for a warning.
    std::vector<std::string> messages;
    /// How many messages there were in all.
    std::size_t messageCount = 0;
};

/// Options for loadIfcModel.
struct IfcReadOptions {
    /// Called between the stages (parsing, geometry, parts); returning false cancels.
    ProgressCallback progress;
};

/// Reads an IFC STEP file through IFC++: geometry (extrusions, B-reps, tessellations, mapped items,
/// boolean results with the openings subtracted) as triangles in metres, colours and transparency
/// from the IFC styles, and for each product its class, Name, GlobalId and storey.
///
/// A product whose geometry fails is counted in failedProducts; the rest of the model loads.
/// @throws FileError naming the file if it is missing, is not an ISO-10303-21 file, is truncated,
///         has a schema other than IFC2X3/IFC4, cannot be parsed, or yields no triangles at all.
/// @throws LimitError if the file is too large for the memory cap; Cancelled if progress says so.
IfcModel loadIfcModel(const std::filesystem::path& file, const IfcReadOptions& options = {});

/// True if @p file's extension is .ifc (any case); the file is not opened.
bool isIfcFile(const std::filesystem::path& file);

}  // namespace bauvox::importers
