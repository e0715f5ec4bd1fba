#include "bauvox/core/Mesh.hpp"
#include "bauvox/core/MessageText.hpp"

#include <algorithm>
#include <cctype>
#include <string>

#include "bauvox/core/Error.hpp"

namespace bauvox {

namespace {
void extendByPart(Box3& box, const Mesh& mesh, const MeshPart& part) {
    // 64-bit end: firstIndex + indexCount of an unvalidated part may pass 2^32.
    const std::uint64_t end = std::uint64_t{part.firstIndex} + part.indexCount;
    for (std::uint64_t i = part.firstIndex; i < end && i < mesh.indices.size(); ++i) {
        const std::uint32_t v = mesh.indices[i];
        if (v < mesh.positions.size()) box.extend(glm::dvec3(mesh.positions[v]));
    }
}

Box3 boundsOf(const Mesh& mesh, bool visibleOnly) {
    Box3 box;
    for (const MeshPart& part : mesh.parts) {
        if (visibleOnly && !part.visible) continue;
        extendByPart(box, mesh, part);
    }
    return box;
}
}  // namespace

Box3 Mesh::partBounds(std::size_t part) const noexcept {
    Box3 box;
    if (part < parts.size()) extendByPart(box, *this, parts[part]);
    return box;
}

Box3 Mesh::bounds() const noexcept { return boundsOf(*this, true); }

std::size_t Mesh::findRoom(std::string_view name) const {
    const auto lower = [](std::string_view text) {
        std::string out(text);
        std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
        return out;
    };
    std::vector<std::size_t> exact, folded;
    std::string rooms;  // the first dozen, for the message
    std::size_t roomCount = 0;
    for (std::size_t i = 0; i < parts.size(); ++i) {
        const MeshPart& p = parts[i];
        if (!p.isRoom()) continue;
        if (++roomCount <= 12) {
            if (!rooms.empty()) rooms += ", ";
            rooms += quoteForMessage(p.longName.empty() ? p.name : p.name + " " + p.longName);
        }
        if (p.name == name || p.longName == name || p.id == name) exact.push_back(i);
        else if (lower(p.name) == lower(name) || lower(p.longName) == lower(name)) folded.push_back(i);
    }
    if (roomCount > 12) rooms.append(", ... (").append(std::to_string(roomCount)).append(" in all)");
    if (roomCount == 0) throw Error("the model has no rooms (IfcSpace) to find " + quoteForMessage(name) + " in");
    const std::vector<std::size_t>& found = exact.empty() ? folded : exact;
    if (found.size() == 1) return found.front();
    if (found.empty()) throw Error("the model has no room " + quoteForMessage(name) + "; its rooms: " + rooms);
    throw Error("several rooms are named " + quoteForMessage(name) + ": give one's number or GlobalId instead; its rooms: " + rooms);
}

Box3 Mesh::allBounds() const noexcept { return boundsOf(*this, false); }

std::vector<std::string> Mesh::storeys() const {
    std::vector<std::string> out;
    for (const MeshPart& part : parts) {
        if (!part.storey.empty() && std::find(out.begin(), out.end(), part.storey) == out.end()) {
            out.push_back(part.storey);
        }
    }
    return out;
}

void Mesh::validate() const {
    if (normals.size() != positions.size()) {
        throw Error("mesh has " + std::to_string(positions.size()) + " positions but " +
                    std::to_string(normals.size()) + " normals");
    }
    if (colours.size() != positions.size()) {
        throw Error("mesh has " + std::to_string(positions.size()) + " positions but " +
                    std::to_string(colours.size()) + " colours");
    }
    if (indices.size() % 3 != 0) throw Error("mesh index count is not a multiple of 3");
    for (std::uint32_t v : indices) {
        if (v >= positions.size()) {
            throw Error("mesh index " + std::to_string(v) + " is out of range (" +
                        std::to_string(positions.size()) + " vertices)");
        }
    }
    std::uint64_t expectedStart = 0;
    for (const MeshPart& part : parts) {
        if (part.firstIndex != expectedStart || part.indexCount % 3 != 0) {
            throw Error("mesh part " + quoteForMessage(part.name) + " does not continue the index array in whole triangles");
        }
        expectedStart += part.indexCount;
    }
    if (expectedStart != indices.size()) throw Error("mesh parts do not cover the index array");
}

}  // namespace bauvox
