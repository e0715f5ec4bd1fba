#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "bauvox/core/Box3.hpp"

namespace bauvox {

/// One value of a part's property or quantity set: "IsExternal" = "true", "NetVolume" = "2.34" m³.
struct MeshProperty {
    std::string name;
    /// The value as text: numbers in @ref unit (lengths, areas and volumes converted to metres),
    /// booleans "true"/"false", labels as written.
    std::string value;
    /// SI unit symbol ("m", "m²", "m³", "kg", "s") or the file's own unit name; empty for none.
    std::string unit;
};

/// A named group of properties: an IFC property set ("Pset_WallCommon") or quantity set
/// ("Qto_WallBaseQuantities", "BaseQuantities").
struct MeshPropertySet {
    std::string name;
    std::vector<MeshProperty> properties;
};

/// One named element of a building model: a wall, a slab, a window, the person in the sample room.
/// Its triangles are the index range [firstIndex, firstIndex + indexCount) of Mesh::indices.
struct MeshPart {
    /// Element name ("Wand-Ext-ERDG-1"), or the node name for non-IFC files.
    std::string name;
    /// IFC entity class ("IfcWallStandardCase"); empty for non-IFC files.
    std::string type;
    /// Name of the IfcBuildingStorey that contains the element; empty when there is none.
    std::string storey;
    /// Names of the IfcBuilding, IfcSite and IfcProject above the element in the IFC spatial
    /// structure (the tree project > site > building > storey); empty when there is none.
    std::string building;
    std::string site;
    std::string project;
    /// IFC GlobalId where known, otherwise the node path; unique within a mesh.
    std::string id;
    /// Diffuse colour of the part's first material, RGBA in [0, 1] (for lists and legends; the
    /// renderers use the per-vertex Mesh::colours).
    glm::vec4 colour{0.8f, 0.8f, 0.8f, 1.0f};
    std::uint32_t firstIndex = 0;
    std::uint32_t indexCount = 0;
    /// Hidden parts are neither drawn nor end rays. IFC rooms (IfcSpace) start hidden.
    bool visible = true;

    // What an IFC model says about the element (empty for other formats).
    /// IFC ObjectType: the user's type name ("Basic Wall:Exterior - 300mm").
    std::string objectType;
    /// IFC PredefinedType ("SOLIDWALL", "FLOOR", "WINDOW"); empty when unset or NOTDEFINED.
    std::string predefinedType;
    /// IFC LongName of spatial elements: a room's name beside its number ("Kitchen").
    std::string longName;
    /// True for an IFC room (IfcSpace): never drawn, a clip region and a grid box for imports.
    bool isRoom() const noexcept { return type == "IfcSpace"; }
    /// Names of the element's materials, layers in order, each once.
    std::vector<std::string> materials;
    /// Property sets (IfcPropertySet), the element's own and its type's.
    std::vector<MeshPropertySet> propertySets;
    /// Quantity sets (IfcElementQuantity); lengths, areas and volumes in metres.
    std::vector<MeshPropertySet> quantitySets;
};

/// The building model: an indexed triangle soup in building coordinates (metres, Z up) with one
/// normal and one material colour per vertex, split into named parts. Plain data; the renderer
/// owns the GPU copy.
///
/// Surfaces whose material opacity is below 1 (kOpaqueOpacity; glazing) are translucent: both renderers draw them
/// over the volumes in depth order and they do not end rays (docs/design.md, "Translucent parts").
struct Mesh {
    /// The opacity at which an x-rayed part (ModelSettings::xrayParts) is drawn; glazing that is
    /// already more transparent keeps its own.
    static constexpr float kXrayOpacity = 0.25f;
    /// Opacities from here up are opaque: 1 less a margin, as the GPU's interpolation of three
    /// vertex opacities of 1 can come out a rounding error below 1.
    static constexpr float kOpaqueOpacity = 0.999f;
    /// True if a surface of material opacity @p opacity is translucent rather than opaque.
    static constexpr bool isTranslucent(float opacity) noexcept { return opacity < kOpaqueOpacity; }

    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;
    /// Diffuse RGBA of each vertex's material.
    std::vector<glm::vec4> colours;
    /// Three indices per triangle, grouped by part.
    std::vector<std::uint32_t> indices;
    std::vector<MeshPart> parts;

    std::size_t triangleCount() const noexcept { return indices.size() / 3; }
    /// Box around every vertex referenced by a visible part (empty for an empty mesh).
    Box3 bounds() const noexcept;
    /// Box around every vertex, hidden parts included.
    Box3 allBounds() const noexcept;
    /// Box around the vertices of parts[@p part] (empty when the part has no triangles or there is
    /// no such part): what "frame this part" shows and what a room clips layers to.
    Box3 partBounds(std::size_t part) const noexcept;
    /// Distinct storey names in the order they first appear.
    std::vector<std::string> storeys() const;
    /// The room (IFC IfcSpace part) named @p name: its Name ("0.02"), LongName ("Kitchen") or
    /// GlobalId, exactly, else ignoring case. @throws Error naming the rooms there are when none
    /// or several match, or when the mesh has no rooms.
    std::size_t findRoom(std::string_view name) const;
    /// @throws Error if sizes disagree, an index is out of range, or parts overlap or leave the index array.
    void validate() const;
};

}  // namespace bauvox
