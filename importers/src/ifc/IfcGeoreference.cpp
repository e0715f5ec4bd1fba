#include "ifc/IfcGeoreference.hpp"
#include "ifc/IfcText.hpp"

#include <cmath>
#include <numbers>

#include <ifcpp/IFC4/include/IfcCompoundPlaneAngleMeasure.h>
#include <ifcpp/IFC4/include/IfcCoordinateOperation.h>
#include <ifcpp/IFC4/include/IfcDimensionCount.h>
#include <ifcpp/IFC4/include/IfcDirection.h>
#include <ifcpp/IFC4/include/IfcGeometricRepresentationContext.h>
#include <ifcpp/IFC4/include/IfcGeometricRepresentationSubContext.h>
#include <ifcpp/IFC4/include/IfcLabel.h>
#include <ifcpp/IFC4/include/IfcLengthMeasure.h>
#include <ifcpp/IFC4/include/IfcMapConversion.h>
#include <ifcpp/IFC4/include/IfcProjectedCRS.h>
#include <ifcpp/IFC4/include/IfcReal.h>
#include <ifcpp/IFC4/include/IfcSite.h>

namespace bauvox::importers::ifc {

namespace {

constexpr double kDegreesPerRadian = 180.0 / std::numbers::pi;

/// IfcCompoundPlaneAngleMeasure (degrees, minutes, seconds[, millionths of a second], all of one
/// sign) as decimal degrees; nullopt when it is not that.
std::optional<double> decimalDegrees(const shared_ptr<IfcCompoundPlaneAngleMeasure>& angle) {
    if (!angle || angle->m_vec.size() < 3 || angle->m_vec.size() > 4) return std::nullopt;
    const std::vector<int>& v = angle->m_vec;
    double degrees = std::abs(v[0]) + std::abs(v[1]) / 60.0 + std::abs(v[2]) / 3600.0;
    if (v.size() == 4) degrees += std::abs(v[3]) / 3.6e9;
    const bool negative = v[0] < 0 || v[1] < 0 || v[2] < 0 || (v.size() == 4 && v[3] < 0);
    if (degrees > 360.0) return std::nullopt;
    return negative ? -degrees : degrees;
}

/// The 3-D 'Model' context (or, without one so named, the first 3-D context); sub-contexts are
/// skipped, as they inherit the parent's TrueNorth.
shared_ptr<IfcGeometricRepresentationContext> modelContext(BuildingModel& model) {
    shared_ptr<IfcGeometricRepresentationContext> first;
    for (const auto& [id, entity] : model.getMapIfcEntities()) {
        auto context = dynamic_pointer_cast<IfcGeometricRepresentationContext>(entity);
        if (!context || dynamic_pointer_cast<IfcGeometricRepresentationSubContext>(entity)) continue;
        if (context->m_CoordinateSpaceDimension && context->m_CoordinateSpaceDimension->m_value != 3) continue;
        if (context->m_ContextType && context->m_ContextType->m_value == L"Model") return context;
        if (!first) first = context;
    }
    return first;
}

}  // namespace

IfcGeoreference readGeoreference(BuildingModel& model, double metresPerUnit) {
    IfcGeoreference g;
    if (const auto context = modelContext(model)) {
        if (const auto& north = context->m_TrueNorth; north && north->m_DirectionRatios.size() >= 2 &&
                                                      north->m_DirectionRatios[0] && north->m_DirectionRatios[1]) {
            const double x = north->m_DirectionRatios[0]->m_value, y = north->m_DirectionRatios[1]->m_value;
            if (std::isfinite(x) && std::isfinite(y) && std::hypot(x, y) > 0.0) {
                double degrees = std::atan2(-x, y) * kDegreesPerRadian;
                if (std::abs(degrees) < 1e-9) degrees = 0.0;  // (6e-17, 1): exporters' cos(90 deg)
                g.trueNorthDegrees = degrees;
            }
        }
        for (const weak_ptr<IfcCoordinateOperation>& weak : context->m_HasCoordinateOperation_inverse) {
            const auto conversion = dynamic_pointer_cast<IfcMapConversion>(weak.lock());
            if (!conversion || !conversion->m_Eastings || !conversion->m_Northings || !conversion->m_OrthogonalHeight) continue;
            IfcGeoreference::MapConversion m;
            m.eastings = conversion->m_Eastings->m_value;
            m.northings = conversion->m_Northings->m_value;
            m.orthogonalHeight = conversion->m_OrthogonalHeight->m_value;
            const double a = conversion->m_XAxisAbscissa ? conversion->m_XAxisAbscissa->m_value : 1.0;
            const double b = conversion->m_XAxisOrdinate ? conversion->m_XAxisOrdinate->m_value : 0.0;
            if (std::hypot(a, b) > 0.0) m.xAxisRotationDegrees = std::atan2(b, a) * kDegreesPerRadian;
            if (conversion->m_Scale && conversion->m_Scale->m_value > 0.0) m.scale = conversion->m_Scale->m_value;
            if (const auto crs = dynamic_pointer_cast<IfcProjectedCRS>(conversion->m_TargetCRS); crs && crs->m_Name) {
                m.targetCrs = toUtf8(crs->m_Name->m_value);
            }
            if (std::isfinite(m.eastings) && std::isfinite(m.northings) && std::isfinite(m.orthogonalHeight)) g.mapConversion = m;
            break;
        }
    }
    for (const auto& [id, entity] : model.getMapIfcEntities()) {
        const auto site = dynamic_pointer_cast<IfcSite>(entity);
        if (!site) continue;
        g.latitude = decimalDegrees(site->m_RefLatitude);
        g.longitude = decimalDegrees(site->m_RefLongitude);
        if (site->m_RefElevation && std::isfinite(site->m_RefElevation->m_value)) g.elevation = site->m_RefElevation->m_value * metresPerUnit;
        if (g.latitude || g.longitude) break;  // the first site that says where it is
    }
    return g;
}

}  // namespace bauvox::importers::ifc
