#pragma once

// What an IFC product *is*, beside its geometry: property and quantity sets, materials, types.
// Private to importers/src/ifc (the IFC++ classes appear only as forward declarations).

#include <memory>
#include <optional>

#include <glm/vec4.hpp>

#include "bauvox/core/Mesh.hpp"

class IfcProduct;
class IfcProject;

namespace bauvox::importers::ifc {

/// Factors from the project's units to SI, read from its IfcUnitAssignment.
struct ProjectUnits {
    double length = 1.0;  ///< metres per length unit
    double area = 1.0;    ///< square metres per area unit
    double volume = 1.0;  ///< cubic metres per volume unit
};

/// The project's length, area and volume units; @p metresPerLength is IFC++'s length factor
/// (which also knows conversion-based units such as feet).
ProjectUnits projectUnits(const std::shared_ptr<IfcProject>& project, double metresPerLength);

/// Fills @p part's objectType, predefinedType, longName, materials, propertySets and
/// quantitySets from @p product, its type object and its material associations.
void describeProduct(const IfcProduct& product, const ProjectUnits& units, MeshPart& part);

/// The surface colour (alpha = opacity) of the product's first material that has a styled
/// representation: the fallback when its geometry carries no style (common in IFC2x3 exports).
std::optional<glm::vec4> materialColour(const IfcProduct& product);

}  // namespace bauvox::importers::ifc
