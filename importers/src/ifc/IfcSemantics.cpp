#include "ifc/IfcSemantics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <ifcpp/IFC4/include/IfcBoolean.h>
#include <ifcpp/IFC4/include/IfcColourRgb.h>
#include <ifcpp/IFC4/include/IfcElementQuantity.h>
#include <ifcpp/IFC4/include/IfcIdentifier.h>
#include <ifcpp/IFC4/include/IfcLabel.h>
#include <ifcpp/IFC4/include/IfcLogical.h>
#include <ifcpp/IFC4/include/IfcMaterial.h>
#include <ifcpp/IFC4/include/IfcMaterialConstituent.h>
#include <ifcpp/IFC4/include/IfcMaterialConstituentSet.h>
#include <ifcpp/IFC4/include/IfcMaterialDefinitionRepresentation.h>
#include <ifcpp/IFC4/include/IfcMaterialLayer.h>
#include <ifcpp/IFC4/include/IfcMaterialLayerSet.h>
#include <ifcpp/IFC4/include/IfcMaterialLayerSetUsage.h>
#include <ifcpp/IFC4/include/IfcMaterialList.h>
#include <ifcpp/IFC4/include/IfcMaterialProfile.h>
#include <ifcpp/IFC4/include/IfcMaterialProfileSet.h>
#include <ifcpp/IFC4/include/IfcMaterialProfileSetUsage.h>
#include <ifcpp/IFC4/include/IfcNamedUnit.h>
#include <ifcpp/IFC4/include/IfcNormalisedRatioMeasure.h>
#include <ifcpp/IFC4/include/IfcPresentationStyleAssignment.h>
#include <ifcpp/IFC4/include/IfcProduct.h>
#include <ifcpp/IFC4/include/IfcProject.h>
#include <ifcpp/IFC4/include/IfcPropertyEnumeratedValue.h>
#include <ifcpp/IFC4/include/IfcPropertyListValue.h>
#include <ifcpp/IFC4/include/IfcPropertySet.h>
#include <ifcpp/IFC4/include/IfcPropertySetDefinitionSet.h>
#include <ifcpp/IFC4/include/IfcPropertySingleValue.h>
#include <ifcpp/IFC4/include/IfcQuantityArea.h>
#include <ifcpp/IFC4/include/IfcQuantityCount.h>
#include <ifcpp/IFC4/include/IfcQuantityLength.h>
#include <ifcpp/IFC4/include/IfcQuantityTime.h>
#include <ifcpp/IFC4/include/IfcQuantityVolume.h>
#include <ifcpp/IFC4/include/IfcQuantityWeight.h>
#include <ifcpp/IFC4/include/IfcAreaMeasure.h>
#include <ifcpp/IFC4/include/IfcCountMeasure.h>
#include <ifcpp/IFC4/include/IfcLengthMeasure.h>
#include <ifcpp/IFC4/include/IfcMassMeasure.h>
#include <ifcpp/IFC4/include/IfcTimeMeasure.h>
#include <ifcpp/IFC4/include/IfcVolumeMeasure.h>
#include <ifcpp/IFC4/include/IfcRelAssociatesMaterial.h>
#include <ifcpp/IFC4/include/IfcRelDefinesByProperties.h>
#include <ifcpp/IFC4/include/IfcRelDefinesByType.h>
#include <ifcpp/IFC4/include/IfcSIPrefix.h>
#include <ifcpp/IFC4/include/IfcSIUnit.h>
#include <ifcpp/IFC4/include/IfcSIUnitName.h>
#include <ifcpp/IFC4/include/IfcSpatialElement.h>
#include <ifcpp/IFC4/include/IfcStyledItem.h>
#include <ifcpp/IFC4/include/IfcStyledRepresentation.h>
#include <ifcpp/IFC4/include/IfcSurfaceStyle.h>
#include <ifcpp/IFC4/include/IfcSurfaceStyleShading.h>
#include <ifcpp/IFC4/include/IfcTypeObject.h>
#include <ifcpp/IFC4/include/IfcUnitAssignment.h>
#include <ifcpp/IFC4/include/IfcUnitEnum.h>

#include "ifc/IfcText.hpp"

namespace bauvox::importers::ifc {

namespace {

/// Reference chains in a broken file can loop; no real model nests materials this deep.
constexpr int kMaxMaterialDepth = 8;

std::string number(double v) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.6g", v);
    return buffer;
}

double siPrefixFactor(const shared_ptr<IfcSIPrefix>& prefix) {
    if (!prefix) return 1.0;
    switch (prefix->m_enum) {
        case IfcSIPrefix::ENUM_EXA: return 1e18;
        case IfcSIPrefix::ENUM_PETA: return 1e15;
        case IfcSIPrefix::ENUM_TERA: return 1e12;
        case IfcSIPrefix::ENUM_GIGA: return 1e9;
        case IfcSIPrefix::ENUM_MEGA: return 1e6;
        case IfcSIPrefix::ENUM_KILO: return 1e3;
        case IfcSIPrefix::ENUM_HECTO: return 1e2;
        case IfcSIPrefix::ENUM_DECA: return 1e1;
        case IfcSIPrefix::ENUM_DECI: return 1e-1;
        case IfcSIPrefix::ENUM_CENTI: return 1e-2;
        case IfcSIPrefix::ENUM_MILLI: return 1e-3;
        case IfcSIPrefix::ENUM_MICRO: return 1e-6;
        case IfcSIPrefix::ENUM_NANO: return 1e-9;
        case IfcSIPrefix::ENUM_PICO: return 1e-12;
        case IfcSIPrefix::ENUM_FEMTO: return 1e-15;
        case IfcSIPrefix::ENUM_ATTO: return 1e-18;
    }
    return 1.0;
}

/// A value of a property: the text and, for measures bauvox converts, the SI unit.
MeshProperty valueOf(const std::string& name, const shared_ptr<IfcValue>& value, const ProjectUnits& units) {
    MeshProperty p;
    p.name = name;
    if (!value) return p;
    if (const auto b = dynamic_pointer_cast<IfcBoolean>(value)) {
        p.value = b->m_value ? "true" : "false";
        return p;
    }
    if (const auto l = dynamic_pointer_cast<IfcLogical>(value)) {
        p.value = l->m_value == LOGICAL_TRUE ? "true" : (l->m_value == LOGICAL_FALSE ? "false" : "unknown");
        return p;
    }
    const std::string type = value->className();
    // Units are moved in as std::string: GCC 12 warns falsely (-Wrestrict) on `= "literal"` here.
    const auto setUnit = [&](std::string unit) { p.unit = std::move(unit); };
    const auto convert = [&](double v, double factor, std::string unit) {
        p.value = number(v * factor);
        setUnit(std::move(unit));
    };
    if (const auto len = dynamic_pointer_cast<IfcLengthMeasure>(value)) {  // positive, non-negative too
        convert(len->m_value, units.length, "m");
    } else if (const auto area = dynamic_pointer_cast<IfcAreaMeasure>(value)) {
        convert(area->m_value, units.area, "m²");
    } else if (const auto vol = dynamic_pointer_cast<IfcVolumeMeasure>(value)) {
        convert(vol->m_value, units.volume, "m³");
    } else {
        p.value = toUtf8(value->toString());
        // IFC's default SI units (a project assigning other units for these is not looked at).
        if (type == "IfcThermalTransmittanceMeasure") {
            setUnit("W/(m²·K)");
        } else if (type == "IfcMassMeasure") {
            setUnit("kg");
        } else if (type == "IfcThermodynamicTemperatureMeasure") {
            setUnit("K");
        } else if (type == "IfcPowerMeasure") {
            setUnit("W");
        }
    }
    return p;
}

std::string unitName(const shared_ptr<IfcUnit>& unit) {
    if (const auto si = dynamic_pointer_cast<IfcSIUnit>(unit)) {
        std::string name = si->m_Name ? toUtf8(si->m_Name->toString()) : "";
        if (si->m_Prefix) name = toUtf8(si->m_Prefix->toString()) + name;
        return name;
    }
    if (const auto named = dynamic_pointer_cast<IfcNamedUnit>(unit)) return named->className();
    return "";
}

void addProperty(const shared_ptr<IfcProperty>& property, const ProjectUnits& units, MeshPropertySet& set) {
    if (!property) return;
    const std::string name = textOf(property->m_Name);
    if (const auto single = dynamic_pointer_cast<IfcPropertySingleValue>(property)) {
        MeshProperty p = valueOf(name, single->m_NominalValue, units);
        if (single->m_Unit) p.unit = unitName(single->m_Unit);  // the file's own unit wins
        set.properties.push_back(std::move(p));
    } else if (const auto enumerated = dynamic_pointer_cast<IfcPropertyEnumeratedValue>(property)) {
        MeshProperty p{name, "", ""};
        for (const auto& v : enumerated->m_EnumerationValues) {
            p.value += (p.value.empty() ? "" : ", ") + valueOf(name, v, units).value;
        }
        set.properties.push_back(std::move(p));
    } else if (const auto list = dynamic_pointer_cast<IfcPropertyListValue>(property)) {
        MeshProperty p{name, "", ""};
        for (const auto& v : list->m_ListValues) {
            const MeshProperty item = valueOf(name, v, units);
            p.value += (p.value.empty() ? "" : ", ") + item.value;
            p.unit = item.unit;
        }
        set.properties.push_back(std::move(p));
    }
    // Bounded, table, reference and complex properties are rare in building models: not kept.
}

void addQuantity(const shared_ptr<IfcPhysicalQuantity>& quantity, const ProjectUnits& units, MeshPropertySet& set) {
    if (!quantity) return;
    const auto put = [&](double v, std::string unit) {
        set.properties.push_back(MeshProperty{textOf(quantity->m_Name), number(v), std::move(unit)});
    };
    if (const auto len = dynamic_pointer_cast<IfcQuantityLength>(quantity); len && len->m_LengthValue) {
        put(len->m_LengthValue->m_value * units.length, "m");
    } else if (const auto area = dynamic_pointer_cast<IfcQuantityArea>(quantity); area && area->m_AreaValue) {
        put(area->m_AreaValue->m_value * units.area, "m²");
    } else if (const auto vol = dynamic_pointer_cast<IfcQuantityVolume>(quantity); vol && vol->m_VolumeValue) {
        put(vol->m_VolumeValue->m_value * units.volume, "m³");
    } else if (const auto count = dynamic_pointer_cast<IfcQuantityCount>(quantity); count && count->m_CountValue) {
        put(count->m_CountValue->m_value, "");
    } else if (const auto weight = dynamic_pointer_cast<IfcQuantityWeight>(quantity); weight && weight->m_WeightValue) {
        put(weight->m_WeightValue->m_value, "kg");
    } else if (const auto time = dynamic_pointer_cast<IfcQuantityTime>(quantity); time && time->m_TimeValue) {
        put(time->m_TimeValue->m_value, "s");
    }
    // Complex quantities and quantities without a value are not kept.
}

bool hasSet(const std::vector<MeshPropertySet>& sets, const std::string& name) {
    return std::any_of(sets.begin(), sets.end(), [&](const MeshPropertySet& s) { return s.name == name; });
}

void addDefinition(const shared_ptr<IfcPropertySetDefinition>& definition, const ProjectUnits& units, MeshPart& part) {
    if (const auto pset = dynamic_pointer_cast<IfcPropertySet>(definition)) {
        const std::string name = textOf(pset->m_Name);
        if (hasSet(part.propertySets, name)) return;  // the occurrence's own set overrides its type's
        MeshPropertySet set{name, {}};
        for (const auto& p : pset->m_HasProperties) addProperty(p, units, set);
        part.propertySets.push_back(std::move(set));
    } else if (const auto qset = dynamic_pointer_cast<IfcElementQuantity>(definition)) {
        const std::string name = textOf(qset->m_Name);
        if (hasSet(part.quantitySets, name)) return;
        MeshPropertySet set{name, {}};
        for (const auto& q : qset->m_Quantities) addQuantity(q, units, set);
        part.quantitySets.push_back(std::move(set));
    }
}

void addMaterialNames(const shared_ptr<BuildingEntity>& select, std::vector<std::string>& names, int depth = 0) {
    if (!select || depth > kMaxMaterialDepth) return;
    const auto add = [&](const shared_ptr<IfcMaterial>& material) {
        const std::string name = material ? textOf(material->m_Name) : "";
        if (!name.empty() && std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
    };
    if (const auto material = dynamic_pointer_cast<IfcMaterial>(select)) {
        add(material);
    } else if (const auto list = dynamic_pointer_cast<IfcMaterialList>(select)) {
        for (const auto& m : list->m_Materials) add(m);
    } else if (const auto usage = dynamic_pointer_cast<IfcMaterialLayerSetUsage>(select)) {
        addMaterialNames(usage->m_ForLayerSet, names, depth + 1);
    } else if (const auto layers = dynamic_pointer_cast<IfcMaterialLayerSet>(select)) {
        for (const auto& layer : layers->m_MaterialLayers) addMaterialNames(layer, names, depth + 1);
    } else if (const auto layer = dynamic_pointer_cast<IfcMaterialLayer>(select)) {
        add(layer->m_Material);
    } else if (const auto constituents = dynamic_pointer_cast<IfcMaterialConstituentSet>(select)) {
        for (const auto& c : constituents->m_MaterialConstituents) {
            if (c) add(c->m_Material);
        }
    } else if (const auto profileUsage = dynamic_pointer_cast<IfcMaterialProfileSetUsage>(select)) {
        addMaterialNames(profileUsage->m_ForProfileSet, names, depth + 1);
    } else if (const auto profiles = dynamic_pointer_cast<IfcMaterialProfileSet>(select)) {
        for (const auto& p : profiles->m_MaterialProfiles) {
            if (p) add(p->m_Material);
        }
    }
}

void addMaterialEntities(const shared_ptr<BuildingEntity>& select, std::vector<shared_ptr<IfcMaterial>>& out, int depth = 0) {
    if (!select || depth > kMaxMaterialDepth) return;
    if (const auto material = dynamic_pointer_cast<IfcMaterial>(select)) {
        out.push_back(material);
    } else if (const auto list = dynamic_pointer_cast<IfcMaterialList>(select)) {
        for (const auto& m : list->m_Materials) addMaterialEntities(m, out, depth + 1);
    } else if (const auto usage = dynamic_pointer_cast<IfcMaterialLayerSetUsage>(select)) {
        addMaterialEntities(usage->m_ForLayerSet, out, depth + 1);
    } else if (const auto layers = dynamic_pointer_cast<IfcMaterialLayerSet>(select)) {
        for (const auto& layer : layers->m_MaterialLayers) addMaterialEntities(layer ? layer->m_Material : nullptr, out, depth + 1);
    } else if (const auto layer = dynamic_pointer_cast<IfcMaterialLayer>(select)) {
        addMaterialEntities(layer->m_Material, out, depth + 1);
    } else if (const auto constituents = dynamic_pointer_cast<IfcMaterialConstituentSet>(select)) {
        for (const auto& c : constituents->m_MaterialConstituents) addMaterialEntities(c ? c->m_Material : nullptr, out, depth + 1);
    } else if (const auto profileUsage = dynamic_pointer_cast<IfcMaterialProfileSetUsage>(select)) {
        addMaterialEntities(profileUsage->m_ForProfileSet, out, depth + 1);
    } else if (const auto profiles = dynamic_pointer_cast<IfcMaterialProfileSet>(select)) {
        for (const auto& p : profiles->m_MaterialProfiles) addMaterialEntities(p ? p->m_Material : nullptr, out, depth + 1);
    }
}

/// The material selects associated with @p object (IfcRelAssociatesMaterial).
std::vector<shared_ptr<BuildingEntity>> associatedMaterials(const IfcObjectDefinition& object) {
    std::vector<shared_ptr<BuildingEntity>> out;
    for (const auto& weak : object.m_HasAssociations_inverse) {
        if (const auto rel = dynamic_pointer_cast<IfcRelAssociatesMaterial>(weak.lock()); rel && rel->m_RelatingMaterial) {
            if (auto entity = dynamic_pointer_cast<BuildingEntity>(rel->m_RelatingMaterial)) out.push_back(std::move(entity));
        }
    }
    return out;
}

shared_ptr<IfcTypeObject> typeOf(const IfcProduct& product) {
    for (const auto& weak : product.m_IsTypedBy_inverse) {
        if (const auto rel = weak.lock(); rel && rel->m_RelatingType) return rel->m_RelatingType;
    }
    return nullptr;
}

/// The product's materials, or its type's when it has none of its own.
std::vector<shared_ptr<BuildingEntity>> materialsOf(const IfcProduct& product) {
    std::vector<shared_ptr<BuildingEntity>> selects = associatedMaterials(product);
    if (selects.empty()) {
        if (const auto type = typeOf(product)) selects = associatedMaterials(*type);
    }
    return selects;
}

/// The PredefinedType attribute, which each IFC class declares itself (read by name).
std::string predefinedTypeOf(const IfcProduct& product) {
    std::vector<std::pair<std::string, shared_ptr<BuildingObject>>> attributes;
    product.getAttributes(attributes);
    for (const auto& [name, value] : attributes) {
        if (name != "PredefinedType" || !value) continue;
        std::string text = toUtf8(value->toString());
        text.erase(std::remove(text.begin(), text.end(), '.'), text.end());  // ".SOLIDWALL." in some versions
        if (text == "NOTDEFINED" || text == "USERDEFINED") return "";  // ObjectType then says what it is
        return text;
    }
    return "";
}

std::optional<glm::vec4> surfaceStyleColour(const shared_ptr<IfcSurfaceStyle>& style) {
    if (!style) return std::nullopt;
    for (const auto& element : style->m_Styles) {
        const auto shading = dynamic_pointer_cast<IfcSurfaceStyleShading>(element);  // rendering derives from it
        if (!shading || !shading->m_SurfaceColour) continue;
        const auto channel = [](const shared_ptr<IfcNormalisedRatioMeasure>& c) {
            return c ? static_cast<float>(std::clamp(c->m_value, 0.0, 1.0)) : 0.8f;
        };
        const IfcColourRgb& rgb = *shading->m_SurfaceColour;
        // IFC Transparency: 1 is fully transparent, 0 (the default) opaque.
        const float opacity = shading->m_Transparency
                                  ? 1.0f - static_cast<float>(std::clamp(shading->m_Transparency->m_value, 0.0, 1.0))
                                  : 1.0f;
        return glm::vec4(channel(rgb.m_Red), channel(rgb.m_Green), channel(rgb.m_Blue), opacity);
    }
    return std::nullopt;
}

std::optional<glm::vec4> styledItemColour(const shared_ptr<IfcStyledItem>& item) {
    if (!item) return std::nullopt;
    for (const auto& style : item->m_Styles) {
        if (auto c = surfaceStyleColour(dynamic_pointer_cast<IfcSurfaceStyle>(style))) return c;
        // IFC2x3 wraps the styles in an IfcPresentationStyleAssignment.
        if (const auto assignment = dynamic_pointer_cast<IfcPresentationStyleAssignment>(style)) {
            for (const auto& inner : assignment->m_Styles) {
                if (auto c = surfaceStyleColour(dynamic_pointer_cast<IfcSurfaceStyle>(inner))) return c;
            }
        }
    }
    return std::nullopt;
}

}  // namespace

ProjectUnits projectUnits(const shared_ptr<IfcProject>& project, double metresPerLength) {
    ProjectUnits units;
    units.length = metresPerLength;
    // Without an explicit area or volume unit, IFC takes the length unit's square and cube.
    units.area = metresPerLength * metresPerLength;
    units.volume = units.area * metresPerLength;
    if (!project || !project->m_UnitsInContext) return units;
    for (const shared_ptr<IfcUnit>& unit : project->m_UnitsInContext->m_Units) {
        const auto si = dynamic_pointer_cast<IfcSIUnit>(unit);
        if (!si || !si->m_UnitType) continue;
        const double prefix = siPrefixFactor(si->m_Prefix);
        if (si->m_UnitType->m_enum == IfcUnitEnum::ENUM_AREAUNIT) units.area = prefix * prefix;
        if (si->m_UnitType->m_enum == IfcUnitEnum::ENUM_VOLUMEUNIT) units.volume = prefix * prefix * prefix;
    }
    return units;
}

void describeProduct(const IfcProduct& product, const ProjectUnits& units, MeshPart& part) {
    part.objectType = textOf(product.m_ObjectType);
    part.predefinedType = predefinedTypeOf(product);
    if (const auto* spatial = dynamic_cast<const IfcSpatialElement*>(&product)) part.longName = textOf(spatial->m_LongName);

    for (const auto& select : materialsOf(product)) addMaterialNames(select, part.materials);

    for (const auto& weak : product.m_IsDefinedBy_inverse) {
        const auto rel = weak.lock();
        if (!rel || !rel->m_RelatingPropertyDefinition) continue;
        if (const auto definition = dynamic_pointer_cast<IfcPropertySetDefinition>(rel->m_RelatingPropertyDefinition)) {
            addDefinition(definition, units, part);
        } else if (const auto set = dynamic_pointer_cast<IfcPropertySetDefinitionSet>(rel->m_RelatingPropertyDefinition)) {
            for (const auto& d : set->m_vec) addDefinition(d, units, part);
        }
    }
    if (const auto type = typeOf(product)) {
        for (const auto& d : type->m_HasPropertySets) addDefinition(d, units, part);
    }
}

std::optional<glm::vec4> materialColour(const IfcProduct& product) {
    std::vector<shared_ptr<IfcMaterial>> materials;
    for (const auto& select : materialsOf(product)) addMaterialEntities(select, materials);
    for (const auto& material : materials) {
        if (!material) continue;
        for (const auto& weak : material->m_HasRepresentation_inverse) {
            const auto definition = weak.lock();
            if (!definition) continue;
            for (const auto& representation : definition->m_Representations) {
                if (!representation) continue;
                for (const auto& item : representation->m_Items) {
                    if (auto c = styledItemColour(dynamic_pointer_cast<IfcStyledItem>(item))) return c;
                }
            }
        }
    }
    return std::nullopt;
}

}  // namespace bauvox::importers::ifc
