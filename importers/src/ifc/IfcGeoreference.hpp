#pragma once

#include <ifcpp/model/BuildingModel.h>

#include "bauvox/importers/IfcModel.hpp"

namespace bauvox::importers::ifc {

/// True north, the site's reference position and the IFC4 map conversion of @p model, as the file
/// records them; @p metresPerUnit converts the project's lengths. Absent or malformed entries are
/// left out (a georeference is documentation here, never a reason to refuse a model).
IfcGeoreference readGeoreference(BuildingModel& model, double metresPerUnit);

}  // namespace bauvox::importers::ifc
