#pragma once

#include <string>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "bauvox/core/Mesh.hpp"

namespace bauvox {

/// Builds a Mesh from simple solids, one MeshPart at a time: the sample scenes and the tests use it.
/// Faces are wound counter-clockwise seen from outside; normals point outwards.
class MeshBuilder {
public:
    /// Starts a new part; the shapes added until the next beginPart() belong to it. @p type and
    /// @p predefinedType are the IFC class and PredefinedType (MeshPart), for models written as IFC.
    void beginPart(std::string name, const glm::vec4& colour, std::string type = {}, std::string predefinedType = {});
    /// A planar quad with corners a, b, c, d in counter-clockwise order seen from its front.
    void addQuad(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c, const glm::vec3& d);
    /// A triangle with corners a, b, c in counter-clockwise order seen from its front.
    void addTriangle(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c);
    /// An axis-aligned box between @p min and @p max (six outward faces).
    void addBox(const glm::vec3& min, const glm::vec3& max);
    /// A closed cylinder from @p a to @p b with @p radius and @p segments sides (>= 3).
    void addCylinder(const glm::vec3& a, const glm::vec3& b, float radius, int segments = 24);
    /// A UV sphere with smooth normals.
    void addSphere(const glm::vec3& centre, float radius, int segments = 24, int rings = 12);
    /// An ellipsoid with semi-axes @p radii along x, y, z, smooth normals.
    void addEllipsoid(const glm::vec3& centre, const glm::vec3& radii, int segments = 24, int rings = 12);

    /// The mesh built so far (validated).
    Mesh build() const;

private:
    std::uint32_t vertex(const glm::vec3& p, const glm::vec3& n);
    void triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c);

    Mesh mesh_;
};

}  // namespace bauvox
