#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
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

/// Where a model sits on Earth, as its file records it. None of it is applied: bauvox's building
/// coordinates stay the file's own engineering frame (docs/formats.md, "IFC: the building frame"),
/// so positions agree with the authoring tool's and do not move when georeferencing is added later.
struct IfcGeoreference {
    /// Angle from the model's +Y axis to true north, degrees, counter-clockwise seen from above
    /// (north along -X is +90): the TrueNorth of the 3-D 'Model' context. nullopt when absent.
    std::optional<double> trueNorthDegrees;
    /// IfcSite's RefLatitude / RefLongitude (decimal degrees, north and east positive) and
    /// RefElevation (metres above the datum).
    std::optional<double> latitude;
    std::optional<double> longitude;
    std::optional<double> elevation;
    /// IFC4 IfcMapConversion of the 'Model' context: engineering (x, y, z) to map coordinates,
    /// E = Eastings + Scale (a x - b y), N = Northings + Scale (b x + a y), H = OrthogonalHeight + z,
    /// with (a, b) = the normalised (XAxisAbscissa, XAxisOrdinate).
    struct MapConversion {
        /// Map units of the target CRS (metres for the projected systems in use).
        double eastings = 0.0;
        double northings = 0.0;
        double orthogonalHeight = 0.0;
        /// Angle of the model's +X axis from the map's easting axis, degrees counter-clockwise.
        double xAxisRotationDegrees = 0.0;
        double scale = 1.0;
        /// IfcProjectedCRS Name ("EPSG:25832"), empty when the file gives none.
        std::string targetCrs;
    };
    std::optional<MapConversion> mapConversion;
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
    IfcGeoreference georeference;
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
